# The plugin: what other projects link and call, and the tstn command line.
include(GNUInstallDirs)
tstn_module(tstn_plugin ALIAS tstn::plugin SOURCES
  src/default_model.cpp
  src/deformation_transfer.cpp
  src/methods.cpp
  src/network_method.cpp
  src/version.cpp
)
target_compile_definitions(tstn_plugin PRIVATE TSTN_VERSION="${PROJECT_VERSION}"
  TSTN_SOURCE_MODELS_DIR="${PROJECT_SOURCE_DIR}/data/models"
  TSTN_INSTALL_MODELS_DIR="${CMAKE_INSTALL_FULL_DATADIR}/tstn/models")
target_link_libraries(tstn_plugin PUBLIC tstn::geometry tstn::network tstn::eval)

# The commands live in a library so that tests drive the CLI in-process.
add_library(tstn_cli STATIC
  cli/bench_evaluation.cpp
  cli/cli.cpp
  cli/command_animate.cpp
  cli/command_bench.cpp
  cli/command_body.cpp
  cli/command_render.cpp
  cli/command_train.cpp
  cli/command_transfer.cpp
  cli/command_convert.cpp
  cli/command_compare.cpp
  cli/command_demo.cpp
  cli/command_evaluate.cpp
  cli/command_export.cpp
  cli/command_generate.cpp
  cli/command_info.cpp
  cli/input.cpp
  cli/progress.cpp
)
add_library(tstn::cli ALIAS tstn_cli)
target_include_directories(tstn_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cli)
target_link_libraries(tstn_cli
  PUBLIC tstn::plugin
  PRIVATE Boost::program_options nlohmann_json::nlohmann_json flann::flann_cpp tstn_warnings)

add_executable(tstn cli/main.cpp)
target_link_libraries(tstn PRIVATE tstn_cli tstn_warnings)
