# Metrics, error fields, tables and rendering over geometry core types.
tstn_module(tstn_eval ALIAS tstn::eval SOURCES
  src/cgal_surface_hausdorff.cpp
  src/compare.cpp
  src/contact_score.cpp
  src/edge_error.cpp
  src/frame_series.cpp
  src/hausdorff.cpp
  src/heat_map.cpp
  src/per_vertex_error.cpp
  src/plot.cpp
  src/render.cpp
  src/rmsd.cpp
  src/sequence_metrics.cpp
  src/table.cpp
  src/velocity.cpp
  src/write_png.cpp
)
target_link_libraries(tstn_eval PUBLIC tstn::geometry PRIVATE CGAL::CGAL PNG::PNG $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
