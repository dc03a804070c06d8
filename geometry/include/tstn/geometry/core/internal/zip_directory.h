// The central directory of a zip archive held in memory: the container of NumPy's .npz files and of
// libtorch's checkpoints. Every offset and size is checked against the bytes before it is used, so a
// damaged or hostile directory gives an error, never a read outside the buffer.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace tstn::geometry::internal {

// Little-endian integers at `at`; the caller has checked that the bytes are there.
std::uint16_t le16(const std::string& bytes, std::size_t at);
std::uint32_t le32(const std::string& bytes, std::size_t at);
std::uint64_t le64(const std::string& bytes, std::size_t at);

struct ZipEntry {
  std::string name;
  std::uint16_t method = 0;  // 0 stored, 8 deflated
  std::uint64_t compressed = 0, uncompressed = 0;
  std::uint64_t local_offset = 0;  // of the entry's local header
};

// The entries in directory order, with zip64 sizes and offsets applied. Throws tstn::InvalidInput
// naming `file` when there is no end-of-directory record (with `hint` as the hint) or the directory
// runs past the bytes.
std::vector<ZipEntry> read_zip_directory(const std::string& bytes, const std::string& file, const std::string& hint);

// Where the entry's data starts: its local header is checked, and its `compressed` bytes lie inside
// `bytes`. Throws tstn::InvalidInput naming `file` and calling the entry `what`.
std::size_t zip_entry_data(const std::string& bytes, const ZipEntry& entry, const std::string& what,
                           const std::string& file);

}  // namespace tstn::geometry::internal
