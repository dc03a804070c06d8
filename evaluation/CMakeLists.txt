# Metrics, error fields and tables over geometry core types.
tstn_module(tstn_eval ALIAS tstn::eval SOURCES
  src/per_vertex_error.cpp
  src/rmsd.cpp
)
target_link_libraries(tstn_eval PUBLIC tstn::geometry)
