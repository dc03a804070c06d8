// Reads a whole file into memory with errors that say why it could not be read.
#pragma once

#include <filesystem>
#include <string>

namespace tstn::geometry::internal {

// Throws tstn::IoError naming the path when it is missing, a folder, not a regular file (after
// following links: a device or pipe never ends), or unreadable.
std::string read_file(const std::filesystem::path& path);

}  // namespace tstn::geometry::internal
