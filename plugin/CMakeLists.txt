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
set_target_properties(tstn_plugin PROPERTIES EXPORT_NAME tstn)
add_library(tstn::tstn ALIAS tstn_plugin)

# The CGAL adapter is header-only templates over the Surface_mesh's point type.
add_library(tstn_cgal INTERFACE)
add_library(tstn::cgal ALIAS tstn_cgal)
target_link_libraries(tstn_cgal INTERFACE tstn_plugin CGAL::CGAL)
set_target_properties(tstn_cgal PROPERTIES EXPORT_NAME cgal)

# The PCL adapter: one translation unit with PCL's headers.
tstn_module(tstn_pcl ALIAS tstn::pcl SOURCES src/pcl_polygon_mesh.cpp)
target_include_directories(tstn_pcl SYSTEM PUBLIC ${PCL_INCLUDE_DIRS})
target_link_libraries(tstn_pcl PUBLIC tstn_plugin ${PCL_COMMON_LIBRARIES})
set_target_properties(tstn_pcl PROPERTIES EXPORT_NAME pcl)

# The commands live in a library so that tests drive the CLI in-process.
add_library(tstn_cli STATIC
  cli/bench_suites.cpp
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
  cli/command_plot.cpp
  cli/input.cpp
  cli/launcher.cpp
  cli/progress.cpp
)
add_library(tstn::cli ALIAS tstn_cli)
target_include_directories(tstn_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cli)
target_link_libraries(tstn_cli
  PUBLIC tstn::plugin
  PRIVATE Boost::program_options nlohmann_json::nlohmann_json flann::flann_cpp tstn_warnings)

add_executable(tstn cli/main.cpp)
target_link_libraries(tstn PRIVATE tstn_cli tstn_warnings)

# Installation: headers, libraries, the tstn binary, the shipped model and a CMake package, so that
# a consumer writes find_package(tstn CONFIG REQUIRED) and links tstn::tstn, tstn::cgal, tstn::pcl.
include(CMakePackageConfigHelpers)
foreach(target tstn_geometry tstn_network tstn_eval)
  string(REPLACE "tstn_" "" short ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${short})
endforeach()
set_target_properties(tstn_cxx PROPERTIES EXPORT_NAME cxx)
install(TARGETS tstn_cxx tstn_geometry tstn_network tstn_eval tstn_plugin tstn_cgal tstn_pcl
  EXPORT tstnTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS tstn RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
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
