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
# The Python module's benchmark (tstn bench python), found the same way, run by the interpreter the
# module was built for.
configure_file(bench_python.py ${PROJECT_BINARY_DIR}/plugin/bench_python.py COPYONLY)
install(PROGRAMS bench_python.py DESTINATION ${CMAKE_INSTALL_DATADIR}/tstn)
if(TSTN_PYTHON)
  target_compile_definitions(tstn-bench PRIVATE TSTN_PYTHON_EXECUTABLE="${Python_EXECUTABLE}"
    TSTN_PYTHON_INSTALL_DIR="${TSTN_PYTHON_INSTALL_DIR}")
else()
  target_compile_definitions(tstn-bench PRIVATE TSTN_PYTHON_EXECUTABLE="python3" TSTN_PYTHON_INSTALL_DIR="")
endif()
