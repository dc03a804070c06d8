# The benchmark suites (`tstn bench`), an executable of their own: the only code that links FLANN
# (which the Hausdorff figures measure against). It lands beside tstn, which runs it.
add_executable(tstn-bench bench_suites.cpp command_bench.cpp main.cpp)
target_link_libraries(tstn-bench PRIVATE tstn_cli flann::flann_cpp tstn_warnings)
set_target_properties(tstn-bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/plugin)
add_dependencies(tstn tstn-bench)
install(TARGETS tstn-bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
