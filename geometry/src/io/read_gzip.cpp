#include "tstn/geometry/io/internal/read_gzip.h"

#include <zlib.h>

#include <algorithm>
#include <system_error>

#include "tstn/geometry/core/error.h"

namespace tstn::geometry::internal {

std::string read_gzip_file(const std::filesystem::path& path) {
  const ErrorLocation where{path.string()};
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw IoError("no such file", where, "check the path");
  gzFile file = gzopen(path.c_str(), "rb");
  if (!file) throw IoError("cannot open the file for reading", where);
  std::string out;
  char buffer[1 << 16];
  while (true) {
    const int n = gzread(file, buffer, sizeof(buffer));
    if (n > 0) out.append(buffer, static_cast<std::size_t>(n));
    if (n < static_cast<int>(sizeof(buffer))) {
      int code = Z_OK;
      const char* message = gzerror(file, &code);
      // zlib reports a stream cut short as Z_BUF_ERROR ("unexpected end of file").
      if (n < 0 || (code != Z_OK && code != Z_STREAM_END)) {
        const std::string what = message ? message : "corrupt data";
        gzclose(file);
        const long line = 1 + static_cast<long>(std::count(out.begin(), out.end(), '\n'));
        throw InvalidInput("the compressed data breaks off (" + what + ")", {path.string(), line},
                           "the file is truncated or corrupt; restore it from the asset package");
      }
      if (n == 0 || gzeof(file)) break;
    }
  }
  gzclose(file);
  return out;
}

}  // namespace tstn::geometry::internal
