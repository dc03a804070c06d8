# A consumer of the installed tstn package: a scan in its own topology (here the identity remeshed
# with CGAL, as a scanner would give it) fitted with the body's template, then given a motion.
# Build with -DCMAKE_PREFIX_PATH=<tstn install prefix>.
cmake_minimum_required(VERSION 3.18)
project(tstn_fit_scan LANGUAGES CXX)

find_package(tstn 0.1 CONFIG REQUIRED)

add_executable(fit_scan main.cpp)
target_link_libraries(fit_scan PRIVATE tstn::cgal)
