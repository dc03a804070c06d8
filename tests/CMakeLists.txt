# The GoogleTest suite mirrors the module tree. Tests that read ../shared/data skip with a message
# when it is absent; TSTN_SHARED_DATA overrides where they look.
include(GoogleTest)

set(TSTN_SHARED_DATA_DEFAULT "${PROJECT_SOURCE_DIR}/../shared/data")

function(tstn_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main tstn_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_compile_definitions(${name} PRIVATE
    TSTN_SHARED_DATA_DEFAULT="${TSTN_SHARED_DATA_DEFAULT}" TSTN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set(labels unit ${ARG_LABELS})
  gtest_discover_tests(${name} PROPERTIES LABELS "${labels}" DISCOVERY_TIMEOUT 60)
endfunction()

tstn_test(test_geometry
  SOURCES
    geometry/test_atomic_file.cpp
    geometry/test_error_log.cpp
    geometry/test_mesh_io.cpp
    geometry/test_mesh_io_errors.cpp
    geometry/test_sequence_io.cpp
    geometry/test_topology.cpp
    geometry/test_makehuman_base.cpp
    geometry/test_kd_tree.cpp
  LIBS tstn::geometry)

tstn_test(test_network
  SOURCES network/test_tensor_convert.cpp network/test_modules.cpp network/test_losses.cpp
    network/test_trainer.cpp
  LIBS tstn::network)

if(NOT TSTN_NETWORK_ONLY)
  tstn_test(test_bodies
    SOURCES geometry/test_procedural_body.cpp geometry/test_motion.cpp geometry/test_makehuman_body.cpp geometry/test_template_decimation.cpp geometry/test_soft_tissue.cpp geometry/test_dataset.cpp geometry/test_npz_smpl.cpp
      geometry/test_deformation_transfer.cpp
    LIBS tstn::geometry ZLIB::ZLIB)

  tstn_test(test_network_data
    SOURCES network/test_training_data.cpp
    LIBS tstn::network
    LABELS heavy)

  tstn_test(test_evaluation
    SOURCES evaluation/test_rmsd.cpp evaluation/test_render.cpp evaluation/test_hausdorff.cpp
      evaluation/test_metrics.cpp evaluation/test_compare.cpp
    LIBS tstn::eval)

  tstn_test(test_plugin
    SOURCES plugin/test_cli.cpp plugin/test_methods.cpp
    LIBS tstn::cli)

  tstn_test(test_distributed
    SOURCES plugin/test_distributed.cpp
    LIBS tstn::network nlohmann_json::nlohmann_json
    LABELS distributed)
  target_compile_definitions(test_distributed PRIVATE TSTN_BINARY="$<TARGET_FILE:tstn>")
  add_dependencies(test_distributed tstn)

  tstn_test(test_adapters
    SOURCES plugin/test_adapters.cpp
    LIBS tstn::cgal tstn::pcl)

  # cmake --install, then the examples built against the installed package and run.
  add_test(NAME install.examples
    COMMAND ${PROJECT_SOURCE_DIR}/scripts/test_install.sh ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/install-test)
  set_tests_properties(install.examples PROPERTIES LABELS "unit;install" TIMEOUT 1200)

  # A miniature of the benchmark protocol (docs/benchmark.md), so that its pipeline cannot silently break.
  add_test(NAME protocol.tiny
    COMMAND ${PROJECT_SOURCE_DIR}/scripts/test_protocol.sh ${CMAKE_CURRENT_BINARY_DIR}/protocol-tiny $<TARGET_FILE:tstn>)
  set_tests_properties(protocol.tiny PROPERTIES LABELS "unit;protocol" TIMEOUT 900)

  # The installed binary's exit codes, as a shell sees them.
  add_test(NAME cli.version COMMAND tstn --version)
  set_tests_properties(cli.version PROPERTIES PASS_REGULAR_EXPRESSION "^tstn [0-9]+\\.[0-9]+\\.[0-9]+" LABELS unit)
  add_test(NAME cli.bad_option_exits_2
    COMMAND sh -c "\"$0\" info --no-such-option x.obj; test $? -eq 2" $<TARGET_FILE:tstn>)
  add_test(NAME cli.missing_file_exits_1
    COMMAND sh -c "\"$0\" info no-such-file.obj; test $? -eq 1" $<TARGET_FILE:tstn>)
  add_test(NAME cli.demo COMMAND tstn demo --out ${CMAKE_CURRENT_BINARY_DIR}/demo --frames 8 --vertices 800)
  set_tests_properties(cli.bad_option_exits_2 cli.missing_file_exits_1 cli.demo PROPERTIES LABELS unit)
endif()
