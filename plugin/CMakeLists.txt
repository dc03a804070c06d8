# plugin: what other projects link and call (the transfer-method interface and its registry, the
# CGAL and PCL adapters, the CMake package) and the tstn command line (docs/design.md, Layout).
include(GNUInstallDirs)

# The TransferMethod interface, the registry of methods, the shipped model's location, and the
# evaluation protocol over registered methods. libtorch stays in network_method.cpp; the sanitized
# build (TSTN_SANITIZE, whose methods do not link libtorch; only the network model library and the
# checkpoint fuzz target do) registers the network methods all the same, and creating one says that
# this build leaves them out (network_unavailable.cpp).
if(TSTN_SANITIZE)
  set(tstn_network_methods network_unavailable.cpp)
else()
  set(tstn_network_methods network_method.cpp)
endif()
tstn_module(tstn_methods ALIAS tstn::methods SUBJECT methods SOURCES
  default_model.cpp evaluate_methods.cpp ${tstn_network_methods} registry.cpp transfer_method.cpp)
target_compile_definitions(tstn_methods PRIVATE
  TSTN_SOURCE_MODELS_DIR="${PROJECT_SOURCE_DIR}/data/models"
  TSTN_INSTALL_MODELS_DIR="${CMAKE_INSTALL_FULL_DATADIR}/tstn/models")
target_link_libraries(tstn_methods PUBLIC tstn::geometry_baselines tstn::evaluation_protocol)
if(NOT TSTN_SANITIZE)
  target_link_libraries(tstn_methods PRIVATE tstn::network_inference)
endif()

# The CGAL adapter: header-only templates over the Surface_mesh's point type.
add_library(tstn_cgal INTERFACE)
add_library(tstn::cgal ALIAS tstn_cgal)
target_link_libraries(tstn_cgal INTERFACE tstn_methods tstn::geometry_fitting CGAL::CGAL)
set_target_properties(tstn_cgal PROPERTIES EXPORT_NAME cgal)

# The PCL adapter: two translation units with PCL's headers.
tstn_module(tstn_pcl ALIAS tstn::pcl SUBJECT pcl SOURCES fit_template.cpp polygon_mesh.cpp)
target_include_directories(tstn_pcl SYSTEM PUBLIC ${PCL_INCLUDE_DIRS})
target_link_libraries(tstn_pcl PUBLIC tstn_methods tstn::geometry_fitting ${PCL_COMMON_LIBRARIES})

# The sanitized build stops here: the adapters' suite runs under the sanitizers without the network.
if(TSTN_SANITIZE)
  return()
endif()

# Umbrella targets for consumers: a module's targets together, and tstn::tstn for all of them.
add_library(tstn_geometry INTERFACE)
target_link_libraries(tstn_geometry INTERFACE tstn_geometry_core tstn_geometry_mesh tstn_geometry_io
  tstn_geometry_bodies tstn_geometry_motion tstn_geometry_dataset tstn_geometry_baselines tstn_geometry_fitting)
add_library(tstn_network INTERFACE)
target_link_libraries(tstn_network INTERFACE tstn_network_model tstn_network_inference tstn_network_training
  tstn_network_session tstn_network_dataset tstn_network_distributed)
add_library(tstn_evaluation INTERFACE)
target_link_libraries(tstn_evaluation INTERFACE tstn_evaluation_metrics tstn_evaluation_report
  tstn_evaluation_protocol)
add_library(tstn_all INTERFACE)
target_link_libraries(tstn_all INTERFACE tstn_geometry tstn_network tstn_evaluation tstn_methods)
foreach(umbrella geometry network evaluation)
  add_library(tstn::${umbrella} ALIAS tstn_${umbrella})
  set_target_properties(tstn_${umbrella} PROPERTIES EXPORT_NAME ${umbrella})
endforeach()
add_library(tstn::tstn ALIAS tstn_all)
set_target_properties(tstn_all PROPERTIES EXPORT_NAME tstn)

# The commands live in libraries so that tests drive the CLI in-process. Each command parses its
# options, calls the library and prints. tstn_cli_core holds the commands that need neither libtorch
# nor the method registry; tstn_cli adds the others and the overview.
add_library(tstn_cli_core STATIC
  cli/command_animate.cpp
  cli/command_body.cpp
  cli/command_compare.cpp
  cli/command_convert.cpp
  cli/command_export.cpp
  cli/command_fit.cpp
  cli/command_generate.cpp
  cli/command_info.cpp
  cli/command_plot.cpp
  cli/command_render.cpp
  cli/input.cpp
  cli/progress.cpp
  cli/run_command.cpp
)
target_include_directories(tstn_cli_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cli)
target_link_libraries(tstn_cli_core
  PUBLIC tstn::geometry tstn::geometry_fitting tstn::evaluation_metrics tstn::evaluation_report Boost::program_options
  PRIVATE nlohmann_json::nlohmann_json tstn_warnings)

add_library(tstn_cli STATIC
  cli/cli.cpp
  cli/command_demo.cpp
  cli/command_evaluate.cpp
  cli/command_train.cpp
  cli/command_transfer.cpp
  cli/launcher.cpp
)
add_library(tstn::cli ALIAS tstn_cli)
target_link_libraries(tstn_cli
  PUBLIC tstn_cli_core tstn::tstn Boost::program_options
  PRIVATE nlohmann_json::nlohmann_json tstn_warnings)

# The registry without the network methods' libtorch (network_unavailable.cpp), for the light front:
# a pose-copy, dt or cpst transfer runs there, and one by a network is handed to tstn-full. Not
# installed: consumers link tstn::methods.
add_library(tstn_methods_light STATIC
  src/methods/default_model.cpp src/methods/evaluate_methods.cpp src/methods/network_unavailable.cpp
  src/methods/registry.cpp src/methods/transfer_method.cpp)
target_include_directories(tstn_methods_light
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src/methods)
target_compile_definitions(tstn_methods_light PRIVATE
  TSTN_SOURCE_MODELS_DIR="${PROJECT_SOURCE_DIR}/data/models"
  TSTN_INSTALL_MODELS_DIR="${CMAKE_INSTALL_FULL_DATADIR}/tstn/models")
target_link_libraries(tstn_methods_light PUBLIC tstn_cxx tstn::geometry_baselines tstn::evaluation_protocol
  PRIVATE tstn_warnings)
set_target_properties(tstn_methods_light PROPERTIES POSITION_INDEPENDENT_CODE ON)

# tstn is a light front that runs the light commands itself, and transfers by every method but the
# networks, and execs tstn-full, beside it, for the others: `tstn --version`, `tstn info`, `tstn
# compare` and `tstn transfer --method dt` do not load libtorch (front.cpp).
add_executable(tstn cli/front.cpp cli/command_transfer.cpp)
target_link_libraries(tstn PRIVATE tstn_cli_core tstn_methods_light nlohmann_json::nlohmann_json tstn_warnings)
add_executable(tstn-full cli/main.cpp)
target_link_libraries(tstn-full PRIVATE tstn_cli tstn_warnings)
add_dependencies(tstn tstn-full)

# The Python module: tstn._core without libtorch, tstn._network with it (plugin/python).
if(TSTN_PYTHON)
  add_subdirectory(python)
endif()

# Installation: headers, libraries, the tstn and tstn-bench binaries, the shipped model and a CMake
# package, so that a consumer writes find_package(tstn CONFIG REQUIRED) and links tstn::tstn,
# tstn::cgal, tstn::pcl or any module target.
include(CMakePackageConfigHelpers)
set_target_properties(tstn_cxx PROPERTIES EXPORT_NAME cxx)
get_property(tstn_modules GLOBAL PROPERTY TSTN_INSTALLED_TARGETS)
install(TARGETS tstn_cxx ${tstn_modules} tstn_cgal tstn_geometry tstn_network tstn_evaluation tstn_all
  EXPORT tstnTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS tstn tstn-full RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
foreach(module geometry network evaluation plugin)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${module}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endforeach()
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/models DESTINATION ${CMAKE_INSTALL_DATADIR}/tstn)
set(TSTN_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/tstn)
install(EXPORT tstnTargets NAMESPACE tstn:: DESTINATION ${TSTN_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/tstnConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/tstnConfig.cmake INSTALL_DESTINATION ${TSTN_CMAKE_DIR}
  PATH_VARS CMAKE_INSTALL_DATADIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/tstnConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/tstnConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/tstnConfigVersion.cmake
  DESTINATION ${TSTN_CMAKE_DIR})
