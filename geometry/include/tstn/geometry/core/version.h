// The version of the tstn library and tools, as exported to CMake consumers.
#pragma once

#include <string_view>

namespace tstn {

// "MAJOR.MINOR.PATCH", the project version of CMakeLists.txt.
std::string_view version();

}  // namespace tstn
