# A consumer of the installed tstn package: a CGAL scan-processing step that retargets a motion
# onto an identity scan. Build with -DCMAKE_PREFIX_PATH=<tstn install prefix>.
cmake_minimum_required(VERSION 3.18)
project(tstn_cgal_pipeline LANGUAGES CXX)

find_package(tstn 0.1 CONFIG REQUIRED)
message(STATUS "tstn ${tstn_VERSION}")

add_executable(cgal_pipeline main.cpp)
target_link_libraries(cgal_pipeline PRIVATE tstn::cgal)
