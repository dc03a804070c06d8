# evaluation: metrics, reports and the evaluation protocol, one static library per subject folder
# (docs/design.md, Layout), over the geometry types.

# Table 1's metrics: Hausdorff (vertex, exact; surface, bounded error), RMSD, velocity, edges,
# contacts, per-vertex error, the regression check of `tstn compare`. CGAL stays in
# surface_hausdorff.cpp.
tstn_module(tstn_evaluation_metrics ALIAS tstn::evaluation_metrics SUBJECT metrics SOURCES
  compare.cpp contact_score.cpp edge_error.cpp frame_series.cpp hausdorff.cpp per_vertex_error.cpp rmsd.cpp
  sequence_metrics.cpp surface_hausdorff.cpp velocity.cpp)
target_link_libraries(tstn_evaluation_metrics PUBLIC tstn::geometry_bodies PRIVATE CGAL::CGAL)

# What people read: results tables, heat maps, renders, plots, PNG.
tstn_module(tstn_evaluation_report ALIAS tstn::evaluation_report SUBJECT report SOURCES
  heat_map.cpp plot.cpp render.cpp table.cpp write_gif.cpp write_png.cpp)
target_link_libraries(tstn_evaluation_report PUBLIC tstn::geometry_io
  PRIVATE PNG::PNG GIF::GIF $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)

# The evaluation protocol: triples, the run over methods, aggregation, heat maps.
tstn_module(tstn_evaluation_protocol ALIAS tstn::evaluation_protocol SUBJECT protocol SOURCES
  evaluation_protocol.cpp)
target_link_libraries(tstn_evaluation_protocol PUBLIC tstn::evaluation_metrics tstn::evaluation_report
  tstn::geometry_dataset)
