#include "tstn/geometry/core/internal/read_file.h"

#include <fstream>
#include <sstream>
#include <system_error>

#include "tstn/geometry/core/error.h"

namespace tstn::geometry::internal {

std::string read_file(const std::filesystem::path& path) {
  const ErrorLocation where{path.string()};
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status)) {
    throw IoError("no such file", where, "check the path");
  }
  if (std::filesystem::is_directory(status)) {
    throw IoError("is a folder, not a file", where);
  }
  // A device or pipe (a link to /dev/zero, say) has no end to read to: regular files only.
  if (!std::filesystem::is_regular_file(status)) {
    throw IoError("is not a regular file (a device, pipe or socket)", where, "give a file on disk");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError("cannot open the file for reading", where, "check its permissions");
  std::string bytes;
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec) bytes.reserve(static_cast<std::size_t>(size));
  bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  if (in.bad()) throw IoError("reading the file failed", where);
  return bytes;
}

}  // namespace tstn::geometry::internal
