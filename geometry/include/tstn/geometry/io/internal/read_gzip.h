// Reads a whole gzip-compressed text file, with errors that name the file and, for a truncated or
// corrupt stream, the line where it broke off.
#pragma once

#include <filesystem>
#include <string>

namespace tstn::geometry::internal {

// Throws tstn::IoError for a missing or unreadable file and tstn::InvalidInput for a corrupt or
// truncated stream.
std::string read_gzip_file(const std::filesystem::path& path);

}  // namespace tstn::geometry::internal
