# A consumer of the installed tstn package: pcl::PolygonMesh in, shape transfer, PLY out.
# Build with -DCMAKE_PREFIX_PATH=<tstn install prefix>.
cmake_minimum_required(VERSION 3.18)
project(tstn_pcl_pipeline LANGUAGES CXX)

find_package(tstn 0.1 CONFIG REQUIRED)

add_executable(pcl_pipeline main.cpp)
target_link_libraries(pcl_pipeline PRIVATE tstn::pcl)
