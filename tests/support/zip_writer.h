// Zip archives for tests, built by hand from their entries (the layout numpy.savez and libtorch
// write), so that readers are tested against real bytes. Needs no zlib: a deflated entry comes
// with its body already compressed.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace tstn::test {

struct ZipOut {
  std::string name;
  std::string data;       // the entry's bytes
  std::string body;       // its deflate stream when `deflated`; unused otherwise
  bool deflated = false;
  // A deflated entry copied from another archive without inflating it: its CRC-32 and size there.
  // Unused when inflated_size is 0 (the CRC and size are then those of `data`).
  std::uint32_t crc = 0;
  std::uint64_t inflated_size = 0;
};

// `text` as one deflate block of type "stored" (final, type 0: LEN, ~LEN, then the bytes; at most
// 65,535 of them), so that a test can write a deflated record without zlib.
inline std::string deflated_as_stored(const std::string& text) {
  const std::string head = {'\x01', static_cast<char>(text.size() & 0xff), static_cast<char>(text.size() >> 8),
                            static_cast<char>(~text.size() & 0xff), static_cast<char>((~text.size() >> 8) & 0xff)};
  return head + text;
}

inline std::uint32_t crc32_of(const std::string& data) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (unsigned char b : data) {
    c ^= b;
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
  }
  return ~c;
}

inline std::string zip_bytes(const std::vector<ZipOut>& entries) {
  std::string zip, directory;
  auto u16 = [](std::string& s, unsigned v) { s += static_cast<char>(v & 0xff); s += static_cast<char>((v >> 8) & 0xff); };
  auto u32 = [&u16](std::string& s, std::uint32_t v) { u16(s, v & 0xffff); u16(s, v >> 16); };
  for (const auto& e : entries) {
    const std::string& body = e.deflated ? e.body : e.data;
    const unsigned method = e.deflated ? 8 : 0;
    const bool copied = e.deflated && e.inflated_size != 0;
    const std::uint32_t crc = copied ? e.crc : crc32_of(e.data);
    const auto size = static_cast<std::uint32_t>(copied ? e.inflated_size : e.data.size());
    const auto offset = static_cast<std::uint32_t>(zip.size());
    u32(zip, 0x04034b50); u16(zip, 20); u16(zip, 0); u16(zip, method); u16(zip, 0); u16(zip, 0);
    u32(zip, crc); u32(zip, static_cast<std::uint32_t>(body.size())); u32(zip, size);
    u16(zip, static_cast<unsigned>(e.name.size())); u16(zip, 0); zip += e.name; zip += body;
    u32(directory, 0x02014b50); u16(directory, 20); u16(directory, 20); u16(directory, 0); u16(directory, method);
    u16(directory, 0); u16(directory, 0); u32(directory, crc); u32(directory, static_cast<std::uint32_t>(body.size()));
    u32(directory, size); u16(directory, static_cast<unsigned>(e.name.size()));
    u16(directory, 0); u16(directory, 0); u16(directory, 0); u16(directory, 0); u32(directory, 0); u32(directory, offset);
    directory += e.name;
  }
  const auto dir_offset = static_cast<std::uint32_t>(zip.size());
  zip += directory;
  u32(zip, 0x06054b50); u16(zip, 0); u16(zip, 0); u16(zip, static_cast<unsigned>(entries.size()));
  u16(zip, static_cast<unsigned>(entries.size())); u32(zip, static_cast<std::uint32_t>(directory.size()));
  u32(zip, dir_offset); u16(zip, 0);
  return zip;
}

}  // namespace tstn::test
