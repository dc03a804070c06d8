cmake_minimum_required(VERSION 3.18)
# C is enabled because VTK, which PCL's io component pulls in on Debian 12, needs it.
project(tstn VERSION 0.1.0 DESCRIPTION "Temporal Shape Transfer Network" LANGUAGES C CXX)

option(TSTN_NETWORK_ONLY
  "Build only the targets that need nothing but Eigen and libtorch: geometry core and mesh, and the network model, inference, training and (with Gloo) distributed targets (for a CUDA libtorch on a GPU machine)"
  OFF)
option(TSTN_BUILD_TESTS "Build the GoogleTest suite" ON)
option(TSTN_PYTHON "Build the Python module tstn (pybind11, numpy; plugin/python, docs/python.md)" ON)
option(TSTN_SANITIZE
  "Build the targets without libtorch (geometry, evaluation, the methods without the network, the CGAL and PCL adapters), their tests, the network model library and the fuzz targets, under AddressSanitizer and UndefinedBehaviorSanitizer (needs clang; scripts/sanitize.sh)"
  OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(TstnCompiler)
include(TstnDependencies)

add_subdirectory(geometry)
if(TSTN_SANITIZE)
  add_subdirectory(network)  # the model library only, for the checkpoint loader's fuzz target
  add_subdirectory(evaluation)
  add_subdirectory(plugin)  # the methods without the network, and the CGAL and PCL adapters
else()
  add_subdirectory(network)
  if(NOT TSTN_NETWORK_ONLY)
    add_subdirectory(evaluation)
    add_subdirectory(plugin)
    add_subdirectory(bench)
  endif()
endif()

if(TSTN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
