#include "tstn/geometry/core/internal/zip_directory.h"

#include "tstn/geometry/core/error.h"

namespace tstn::geometry::internal {

std::uint32_t le32(const std::string& b, std::size_t at) {
  std::uint32_t v = 0;
  for (int k = 3; k >= 0; --k) v = (v << 8) | static_cast<unsigned char>(b[at + static_cast<std::size_t>(k)]);
  return v;
}
std::uint16_t le16(const std::string& b, std::size_t at) {
  return static_cast<std::uint16_t>(static_cast<unsigned char>(b[at]) | (static_cast<unsigned char>(b[at + 1]) << 8));
}
std::uint64_t le64(const std::string& b, std::size_t at) {
  return static_cast<std::uint64_t>(le32(b, at)) | (static_cast<std::uint64_t>(le32(b, at + 4)) << 32);
}

std::vector<ZipEntry> read_zip_directory(const std::string& b, const std::string& file, const std::string& hint) {
  // The end-of-central-directory record is in the last 64 KiB + 22 bytes.
  std::size_t eocd = std::string::npos;
  if (b.size() >= 22) {
    const std::size_t lowest = b.size() > 22 + 65535 ? b.size() - 22 - 65535 : 0;
    for (std::size_t i = b.size() - 22 + 1; i-- > lowest;) {
      if (le32(b, i) == 0x06054b50) {
        eocd = i;
        break;
      }
    }
  }
  if (eocd == std::string::npos) throw InvalidInput("not a zip archive (no end-of-directory record)", {file}, hint);
  std::uint64_t count = le16(b, eocd + 10);
  std::uint64_t dir = le32(b, eocd + 16);
  // Zip64: the locator sits just before the record.
  if ((count == 0xFFFF || dir == 0xFFFFFFFF) && eocd >= 20 && le32(b, eocd - 20) == 0x07064b50) {
    const std::uint64_t z64 = le64(b, eocd - 20 + 8);
    if (z64 <= b.size() && b.size() - z64 >= 56 && le32(b, static_cast<std::size_t>(z64)) == 0x06064b50) {
      count = le64(b, static_cast<std::size_t>(z64) + 32);
      dir = le64(b, static_cast<std::size_t>(z64) + 48);
    }
  }
  std::vector<ZipEntry> entries;
  if (dir > b.size()) throw InvalidInput("the zip directory starts past the end of the file", {file});
  std::size_t p = static_cast<std::size_t>(dir);
  for (std::uint64_t k = 0; k < count; ++k) {
    if (p > b.size() || b.size() - p < 46 || le32(b, p) != 0x02014b50) {
      throw InvalidInput("the zip directory is corrupt at entry " + std::to_string(k), {file});
    }
    ZipEntry e;
    e.method = le16(b, p + 10);
    e.compressed = le32(b, p + 20);
    e.uncompressed = le32(b, p + 24);
    const std::uint16_t name_len = le16(b, p + 28), extra_len = le16(b, p + 30), comment_len = le16(b, p + 32);
    if (b.size() - p - 46 < std::size_t{name_len} + extra_len + comment_len) {
      throw InvalidInput("the zip directory is corrupt at entry " + std::to_string(k) +
                         ": its name and extra fields run past the end of the file", {file});
    }
    e.local_offset = le32(b, p + 42);
    e.name = b.substr(p + 46, name_len);
    // Zip64 extended sizes, in the order the 32-bit fields overflowed; every read stays inside the
    // extra field.
    std::size_t x = p + 46 + name_len;
    const std::size_t x_end = x + extra_len;
    while (x + 4 <= x_end) {
      const std::uint16_t id = le16(b, x), size = le16(b, x + 2);
      if (x + 4 + size > x_end) {
        throw InvalidInput("the zip directory is corrupt at entry " + std::to_string(k) + ": an extra field overruns",
                           {file});
      }
      if (id == 0x0001) {
        std::size_t f = x + 4;
        auto take = [&](std::uint64_t& field) {
          if (field != 0xFFFFFFFF) return;
          if (f + 8 > x + 4 + size) throw InvalidInput("the zip64 field of entry " + std::to_string(k) + " is short", {file});
          field = le64(b, f);
          f += 8;
        };
        take(e.uncompressed);
        take(e.compressed);
        take(e.local_offset);
      }
      x += 4 + size;
    }
    p = x_end + comment_len;
    entries.push_back(std::move(e));
  }
  return entries;
}

std::size_t zip_entry_data(const std::string& b, const ZipEntry& e, const std::string& what, const std::string& file) {
  if (e.local_offset > b.size() || b.size() - e.local_offset < 30 ||
      le32(b, static_cast<std::size_t>(e.local_offset)) != 0x04034b50) {
    throw InvalidInput(what + " is corrupt (bad local header)", {file});
  }
  const auto local = static_cast<std::size_t>(e.local_offset);
  const std::uint64_t start = std::uint64_t{local} + 30 + le16(b, local + 26) + le16(b, local + 28);
  if (start > b.size() || e.compressed > b.size() - start) throw InvalidInput(what + " is truncated", {file});
  return static_cast<std::size_t>(start);
}

}  // namespace tstn::geometry::internal
