# The GoogleTest suite mirrors the module tree: tests/<module>/<subject>/, one executable per subject
# target. Tests that read ../shared/data skip with a message when it is absent (fail under TSTN_CI=1,
# as in .ci/run); TSTN_SHARED_DATA
# overrides where they look.
include(GoogleTest)

set(TSTN_SHARED_DATA_DEFAULT "${PROJECT_SOURCE_DIR}/../shared/data")
# The two paths the tests need, compiled into this one source alone (support/test_paths.h).
add_library(tstn_test_paths STATIC support/test_paths.cpp)
target_link_libraries(tstn_test_paths PRIVATE tstn_cxx tstn_warnings)
target_compile_definitions(tstn_test_paths PRIVATE
  TSTN_SHARED_DATA_DEFAULT="${TSTN_SHARED_DATA_DEFAULT}" TSTN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Labels (ctest -L), each with one meaning; the README's test command runs every label:
#   unit         one subject's GoogleTest suite, in process, seconds a test;
#   integration  the tstn binary or a script across modules (the CLI, install, protocol, bench);
#   heavy        a test of a minute or more (fits, trainings, kill and resume, an install build);
#   plus a subject label where a script has one (install, protocol, reliability, bench, distributed).
# `ctest -L unit` is the quick pass while editing; `ctest -LE heavy` leaves out the slow ones.
#
# tstn_test(<subject folder> LIBS ... [LABELS ...]): every test_*.cpp of tests/<folder>/ as the
# executable test_<folder with _ for />, labelled `unit` unless LABELS says otherwise.
function(tstn_test folder)
  cmake_parse_arguments(ARG "" "" "LIBS;LABELS" ${ARGN})
  string(REPLACE "/" "_" name "test_${folder}")
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/test_*.cpp)
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} tstn_test_paths GTest::gtest GTest::gtest_main tstn_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  set(labels unit)
  if(ARG_LABELS)
    set(labels ${ARG_LABELS})
  endif()
  gtest_discover_tests(${name} PROPERTIES LABELS "${labels}" DISCOVERY_TIMEOUT 60)
endfunction()

# What TSTN_NETWORK_ONLY builds: nothing but Eigen and libtorch.
tstn_test(geometry/core LIBS tstn::geometry_core)
tstn_test(geometry/mesh LIBS tstn::geometry_mesh)
if(NOT TSTN_SANITIZE)
  tstn_test(network/model LIBS tstn::network_model)
  tstn_test(network/inference LIBS tstn::network_inference tstn::network_training)
  tstn_test(network/training LIBS tstn::network_training)
endif()

if(TSTN_NETWORK_ONLY)
  return()
endif()

tstn_test(geometry/io LIBS tstn::geometry_io ZLIB::ZLIB TinyGLTF::TinyGLTF)
tstn_test(geometry/bodies LIBS tstn::geometry_bodies tstn::geometry_motion ZLIB::ZLIB)
tstn_test(geometry/motion LIBS tstn::geometry_motion ZLIB::ZLIB)
tstn_test(geometry/dataset LIBS tstn::geometry_dataset)
tstn_test(geometry/baselines LIBS tstn::geometry_baselines)
tstn_test(geometry/fitting LIBS tstn::geometry_fitting tstn::geometry_motion LABELS heavy)
tstn_test(evaluation/metrics LIBS tstn::evaluation_metrics tstn::geometry_io)
tstn_test(evaluation/report LIBS tstn::evaluation_report PNG::PNG GIF::GIF)
tstn_test(evaluation/protocol LIBS tstn::evaluation_protocol)

# TSTN_SANITIZE: the suites above and the adapters' under ASan and UBSan, and the fuzz targets.
if(TSTN_SANITIZE)
  tstn_test(plugin/adapters LIBS tstn::cgal tstn::pcl)
  add_subdirectory(fuzz)
  return()
endif()
tstn_test(network/session LIBS tstn::network_session nlohmann_json::nlohmann_json)
tstn_test(network/dataset LIBS tstn::network_dataset LABELS heavy)
tstn_test(network/distributed LIBS tstn::network_training nlohmann_json::nlohmann_json LABELS integration distributed)
target_compile_definitions(test_network_distributed PRIVATE TSTN_BINARY="$<TARGET_FILE:tstn>")
add_dependencies(test_network_distributed tstn)
tstn_test(plugin/methods LIBS tstn::methods tstn::network_training)
tstn_test(plugin/cli LIBS tstn::cli GIF::GIF LABELS integration)
tstn_test(plugin/adapters LIBS tstn::cgal tstn::pcl)

# cmake --install, then the examples built against the installed package and run.
add_test(NAME install.examples
  COMMAND ${PROJECT_SOURCE_DIR}/scripts/test_install.sh ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/install-test)
set_tests_properties(install.examples PROPERTIES LABELS "integration;heavy;install" TIMEOUT 1200)

# A miniature of the benchmark protocol (docs/benchmark.md), so that its pipeline cannot silently break.
add_test(NAME protocol.tiny
  COMMAND ${PROJECT_SOURCE_DIR}/scripts/test_protocol.sh ${CMAKE_CURRENT_BINARY_DIR}/protocol-tiny $<TARGET_FILE:tstn>)
set_tests_properties(protocol.tiny PROPERTIES LABELS "integration;heavy;protocol" TIMEOUT 900)

# kill -9 at random points of a training run, then --resume: the same log as an uninterrupted run.
add_test(NAME reliability.kill_resume
  COMMAND ${PROJECT_SOURCE_DIR}/scripts/test_kill_resume.sh ${CMAKE_CURRENT_BINARY_DIR}/kill-resume $<TARGET_FILE:tstn>)
set_tests_properties(reliability.kill_resume PROPERTIES LABELS "integration;heavy;reliability" TIMEOUT 600)

# Each reader's peak memory on large valid files and on issue 29's hostile ones, against the bound of
# docs/reliability.md (4 x the file's size + 64 MB), and the exit status each must give.
add_test(NAME reliability.reader_memory
  COMMAND ${PROJECT_SOURCE_DIR}/scripts/reader_memory.sh ${PROJECT_BINARY_DIR} 0.5 --check)
set_tests_properties(reliability.reader_memory PROPERTIES LABELS "integration;reliability" TIMEOUT 600)

# The installed binary's exit codes, as a shell sees them.
add_test(NAME cli.version COMMAND tstn --version)
set_tests_properties(cli.version PROPERTIES PASS_REGULAR_EXPRESSION "^tstn [0-9]+\\.[0-9]+\\.[0-9]+" LABELS integration)
add_test(NAME cli.bad_option_exits_2
  COMMAND sh -c "\"$0\" info --no-such-option x.obj; test $? -eq 2" $<TARGET_FILE:tstn>)
add_test(NAME cli.missing_file_exits_1
  COMMAND sh -c "\"$0\" info no-such-file.obj; test $? -eq 1" $<TARGET_FILE:tstn>)
add_test(NAME cli.demo COMMAND tstn demo --out ${CMAKE_CURRENT_BINARY_DIR}/demo --frames 8 --vertices 800)
# The front forwards `bench` to tstn-bench: exit 0 and tstn-bench's own help (its suites), not the
# front's error or overview (issue 30: a PASS_REGULAR_EXPRESSION ignored the exit status).
add_test(NAME cli.bench_forwards
  COMMAND bash -c "out=$(\"$0\" bench --help) && grep -q 'bodies|network|evaluation|distributed|transfer|startup|fitting' <<< \"$out\"" $<TARGET_FILE:tstn>)
set_tests_properties(cli.bench_forwards PROPERTIES LABELS integration)
# The bench suites' JSON, the PyTorch twin's architecture check and the transfer suite, at toy sizes.
add_test(NAME bench.suites
  COMMAND ${PROJECT_SOURCE_DIR}/scripts/test_bench.sh $<TARGET_FILE:tstn> ${CMAKE_CURRENT_BINARY_DIR}/bench-test)
set_tests_properties(bench.suites PROPERTIES LABELS "integration;bench" TIMEOUT 600)
set_tests_properties(cli.bad_option_exits_2 cli.missing_file_exits_1 cli.demo PROPERTIES LABELS integration)
# The light front: no libtorch for the light commands, the others through tstn-full with their exit
# codes, and a clear error when tstn-full is missing.
add_test(NAME cli.front
  COMMAND ${PROJECT_SOURCE_DIR}/scripts/test_front.sh $<TARGET_FILE:tstn> ${CMAKE_CURRENT_BINARY_DIR}/front-test)
set_tests_properties(cli.front PROPERTIES LABELS integration TIMEOUT 300)
# The Python module (plugin/python) with pytest: each test file one ctest test, against the built
# tstn command. Bytecode and pytest's cache stay out of the source tree.
if(TARGET tstn_python_core)
  execute_process(COMMAND ${Python_EXECUTABLE} -c "import pytest, numpy" RESULT_VARIABLE tstn_pytest_missing
    OUTPUT_QUIET ERROR_QUIET)
  if(tstn_pytest_missing)
    message(STATUS "tstn: no pytest or numpy for ${Python_EXECUTABLE}; the Python tests are left out "
                   "(apt install python3-pytest python3-numpy)")
    # CI (TSTN_CI=1, as .ci/run sets it) installs them: there their absence fails instead.
    if("$ENV{TSTN_CI}" STREQUAL "1")
      add_test(NAME python.pytest_missing COMMAND sh -c
        "echo 'no pytest or numpy for ${Python_EXECUTABLE} under TSTN_CI=1, where setup.sh installs them' >&2; exit 1")
    endif()
  else()
    file(GLOB tstn_python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/plugin/python/test_*.py)
    foreach(test_file ${tstn_python_tests})
      get_filename_component(test_name ${test_file} NAME_WE)
      add_test(NAME python.${test_name}
        COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test_file}
        WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
      set_tests_properties(python.${test_name} PROPERTIES LABELS "integration;python" TIMEOUT 600
        ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;TSTN_BIN=$<TARGET_FILE:tstn>;TSTN_SHARED_DATA_DEFAULT=${TSTN_SHARED_DATA_DEFAULT}")
    endforeach()
  endif()
endif()

# The .glb through Khronos's glTF-Validator and the .npz through numpy.
add_test(NAME cli.formats
  COMMAND ${PROJECT_SOURCE_DIR}/scripts/test_formats.sh $<TARGET_FILE:tstn> ${CMAKE_CURRENT_BINARY_DIR}/formats-test)
set_tests_properties(cli.formats PROPERTIES LABELS integration TIMEOUT 300
  ENVIRONMENT "TSTN_GLTF_VALIDATOR=${CMAKE_BINARY_DIR}/npm/node_modules/gltf-validator")
