// .npz archives written: .npy version 1.0 entries in a stored zip (APPNOTE 6.3, no zip64), which is
// what numpy.savez writes.
#include <zlib.h>

#include <limits>

#include "mesh_formats.h"
#include "tstn/geometry/core/atomic_file.h"
#include "tstn/geometry/core/error.h"
#include "tstn/geometry/io/npz.h"

namespace tstn::geometry {
namespace {

void put16(std::string& out, std::uint32_t v) { internal::append_little_endian(out, static_cast<std::uint16_t>(v)); }
void put32(std::string& out, std::uint32_t v) { internal::append_little_endian(out, v); }

std::size_t item_size(const std::string& dtype, const std::string& where) {
  if (dtype == "<f4" || dtype == "<i4") return 4;
  if (dtype == "<f8" || dtype == "<i8") return 8;
  throw InvalidInput("cannot write dtype '" + dtype + "'", {where}, "use <f4, <f8, <i4 or <i8");
}

// The .npy file: magic, version 1.0, a header padded with spaces to a multiple of 64 bytes, data.
std::string npy_bytes(const NpyEntry& e, const std::string& name) {
  const std::string where = name + ": '" + e.key + "'";
  std::uint64_t count = 1;
  std::string shape = "(";
  for (std::size_t i = 0; i < e.shape.size(); ++i) {
    if (e.shape[i] < 0) throw InvalidInput("a negative extent in the shape of '" + e.key + "'", {name});
    const auto extent = static_cast<std::uint64_t>(e.shape[i]);
    if (extent != 0 && count > std::numeric_limits<std::uint32_t>::max() / extent) {
      throw InvalidInput("the shape of '" + e.key + "' is too large for an archive without zip64", {name});
    }
    count *= extent;
    shape += (i ? ", " : "") + std::to_string(e.shape[i]);
  }
  shape += e.shape.size() == 1 ? ",)" : ")";
  if (count * item_size(e.dtype, where) != e.data.size()) {
    throw InvalidInput("'" + e.key + "' has " + std::to_string(e.data.size()) + " bytes, its shape " + shape + " of " +
                       e.dtype + " needs " + std::to_string(count * item_size(e.dtype, where)), {name});
  }
  std::string header = "{'descr': '" + e.dtype + "', 'fortran_order': False, 'shape': " + shape + ", }";
  const std::size_t total = ((10 + header.size() + 1 + 63) / 64) * 64;
  header.append(total - 10 - header.size() - 1, ' ');
  header += '\n';
  std::string out = "\x93NUMPY";
  out += '\x01';
  out += '\x00';
  put16(out, static_cast<std::uint32_t>(header.size()));
  return out + header + e.data;
}

}  // namespace

std::string format_npz(const std::vector<NpyEntry>& entries, const std::string& name) {
  constexpr std::uint64_t kLimit = std::numeric_limits<std::uint32_t>::max();
  constexpr std::uint32_t kDate = (0u << 9) | (1u << 5) | 1u;  // 1980-01-01, the format's epoch
  if (entries.size() > 0xFFFF) throw InvalidInput("more than 65535 arrays for one archive", {name});
  std::string zip, directory;
  for (const NpyEntry& e : entries) {
    const std::string file = e.key + ".npy";
    const std::string data = npy_bytes(e, name);
    if (zip.size() + data.size() + file.size() + 30 > kLimit) {
      throw InvalidInput("the archive would pass 4 GiB, which needs zip64", {name}, "write a shorter sequence");
    }
    const std::uint32_t crc = static_cast<std::uint32_t>(
        crc32(0L, reinterpret_cast<const Bytef*>(data.data()), static_cast<uInt>(data.size())));
    const auto size = static_cast<std::uint32_t>(data.size());
    const auto offset = static_cast<std::uint32_t>(zip.size());
    put32(zip, 0x04034b50);  // local file header
    for (std::uint32_t v : {20u, 0u, 0u, 0u, kDate}) put16(zip, v);  // version, flags, stored, time, date
    for (std::uint32_t v : {crc, size, size}) put32(zip, v);
    put16(zip, static_cast<std::uint32_t>(file.size()));
    put16(zip, 0);
    zip += file;
    zip += data;
    put32(directory, 0x02014b50);  // central directory entry
    for (std::uint32_t v : {20u, 20u, 0u, 0u, 0u, kDate}) put16(directory, v);
    for (std::uint32_t v : {crc, size, size}) put32(directory, v);
    for (std::uint32_t v : {static_cast<std::uint32_t>(file.size()), 0u, 0u, 0u, 0u}) put16(directory, v);
    put32(directory, 0);  // external attributes
    put32(directory, offset);
    directory += file;
  }
  if (zip.size() + directory.size() + 22 > kLimit) {
    throw InvalidInput("the archive would pass 4 GiB, which needs zip64", {name}, "write a shorter sequence");
  }
  const auto directory_offset = static_cast<std::uint32_t>(zip.size());
  zip += directory;
  put32(zip, 0x06054b50);  // end of central directory
  for (std::uint32_t v : {0u, 0u, static_cast<std::uint32_t>(entries.size()), static_cast<std::uint32_t>(entries.size())}) {
    put16(zip, v);
  }
  put32(zip, static_cast<std::uint32_t>(directory.size()));
  put32(zip, directory_offset);
  put16(zip, 0);
  return zip;
}

void write_npz(const std::filesystem::path& path, const std::vector<NpyEntry>& entries) {
  const std::string bytes = format_npz(entries, path.string());
  write_file_atomically(path, [&bytes](std::ostream& out) { out.write(bytes.data(), static_cast<std::streamsize>(bytes.size())); });
}

}  // namespace tstn::geometry
