# The benchmark suites (`tstn bench`), an executable of their own: the only code that links FLANN
# (which the Hausdorff figures measure against). It lands beside tstn, which runs it.
add_executable(tstn-bench bench_fitting.cpp bench_report.cpp bench_suites.cpp command_bench.cpp main.cpp)
target_link_libraries(tstn-bench PRIVATE tstn_cli flann::flann_cpp tstn_warnings)
set_target_properties(tstn-bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/plugin)
add_dependencies(tstn tstn-bench)
install(TARGETS tstn-bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The PyTorch twin (tstn bench network --twin), a yardstick script found beside tstn-bench.
configure_file(pytorch_twin.py ${PROJECT_BINARY_DIR}/plugin/pytorch_twin.py COPYONLY)
install(PROGRAMS pytorch_twin.py DESTINATION ${CMAKE_INSTALL_DATADIR}/tstn)
