# Compiler settings shared by every tstn target, as interface targets rather than global flags.

# ccache, when present, makes rebuilds of the heavy CGAL, PCL and torch translation units cheap.
# CCACHE_BASEDIR makes the source tree's paths relative in what ccache hashes, and CCACHE_NOHASHDIR
# leaves the build folder out of the hash of -g builds, so that a second clone of the same commit
# (CI's clean clone, a worktree) hits the cache the first one filled.
find_program(TSTN_CCACHE ccache)
if(TSTN_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(tstn_ccache_launcher "${CMAKE_COMMAND}" -E env "CCACHE_BASEDIR=${CMAKE_SOURCE_DIR}"
      CCACHE_NOHASHDIR=1 "${TSTN_CCACHE}")
  set(CMAKE_C_COMPILER_LAUNCHER ${tstn_ccache_launcher})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${tstn_ccache_launcher})
  message(STATUS "tstn: using ccache at ${TSTN_CCACHE}")
endif()

# Warnings for tstn's own code; linked PRIVATE so that consumers never inherit them.
add_library(tstn_warnings INTERFACE)
add_library(tstn::warnings ALIAS tstn_warnings)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(tstn_warnings INTERFACE
    -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast -Wcast-align
    -Woverloaded-virtual -Wimplicit-fallthrough)
elseif(MSVC)
  target_compile_options(tstn_warnings INTERFACE /W4 /permissive-)
endif()

# The C++ standard, applied to every target through this interface target.
add_library(tstn_cxx INTERFACE)
target_compile_features(tstn_cxx INTERFACE cxx_std_17)

# TSTN_SANITIZE: every tstn target and its tests under ASan and UBSan (any UB aborts), with the
# coverage hooks libFuzzer needs; the fuzz targets add -fsanitize=fuzzer themselves.
if(TSTN_SANITIZE)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "tstn: TSTN_SANITIZE needs clang (libFuzzer): configure with CMAKE_CXX_COMPILER=clang++")
  endif()
  set(tstn_sanitizers -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_compile_options(tstn_cxx INTERFACE ${tstn_sanitizers} -fsanitize=fuzzer-no-link)
  target_link_options(tstn_cxx INTERFACE -fsanitize=address,undefined)
endif()

# tstn_module(<name> ALIAS <alias> SUBJECT <folder> SOURCES ...): one subject folder as one static
# library. Its public headers are in the module's include/ tree (include/tstn/<module>/<folder>/),
# its sources and private headers in src/<folder>/ (docs/design.md, Layout).
function(tstn_module name)
  cmake_parse_arguments(ARG "" "ALIAS;SUBJECT;EXPORT_NAME" "SOURCES" ${ARGN})
  list(TRANSFORM ARG_SOURCES PREPEND "src/${ARG_SUBJECT}/")
  add_library(${name} STATIC ${ARG_SOURCES})
  add_library(${ARG_ALIAS} ALIAS ${name})
  target_include_directories(${name}
    PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src/${ARG_SUBJECT})
  # Warnings are the build's business, not a consumer's: kept out of the installed interface.
  target_link_libraries(${name} PUBLIC tstn_cxx PRIVATE $<BUILD_INTERFACE:tstn_warnings>)
  string(REGEX REPLACE "^tstn::" "" export_name "${ARG_ALIAS}")
  set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME ${export_name})
  set_property(GLOBAL APPEND PROPERTY TSTN_INSTALLED_TARGETS ${name})
endfunction()
