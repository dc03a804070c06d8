// Writes .npy arrays and .npz archives for tests, stored or deflated, C or Fortran order: the
// layout numpy.savez produces, built by hand so that the reader is tested against real bytes.
#pragma once

#include <zlib.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "test_support.h"
#include "zip_writer.h"

namespace tstn::test {

struct NpyOut {
  std::string name;
  std::vector<std::int64_t> shape;
  std::vector<double> values;  // C order
  std::string dtype = "<f8";   // <f8, <f4, >f8, <i4, <u4, |u1, |b1
  bool fortran = false;
};

inline std::string npy_bytes(const NpyOut& a) {
  std::string shape = "(";
  for (std::size_t i = 0; i < a.shape.size(); ++i) shape += (i ? ", " : "") + std::to_string(a.shape[i]);
  if (a.shape.size() == 1) shape += ",";
  shape += ")";
  std::string header = "{'descr': '" + a.dtype + "', 'fortran_order': " + (a.fortran ? "True" : "False") +
                       ", 'shape': " + shape + ", }";
  while ((10 + header.size() + 1) % 64 != 0) header += ' ';
  header += '\n';
  std::string out = "\x93NUMPY";
  out += '\x01';
  out += '\x00';
  out += static_cast<char>(header.size() & 0xff);
  out += static_cast<char>(header.size() >> 8);
  out += header;
  // Element order: C, or Fortran (first index fastest).
  std::vector<double> ordered = a.values;
  if (a.fortran && a.shape.size() > 1) {
    const std::size_t dims = a.shape.size();
    std::vector<std::int64_t> idx(dims, 0);
    for (std::size_t f = 0; f < a.values.size(); ++f) {
      std::int64_t c = 0;
      for (std::size_t d = 0; d < dims; ++d) c = c * a.shape[d] + idx[d];
      ordered[f] = a.values[static_cast<std::size_t>(c)];
      for (std::size_t d = 0; d < dims; ++d) {
        if (++idx[d] < a.shape[d]) break;
        idx[d] = 0;
      }
    }
  }
  const bool big = a.dtype[0] == '>';
  const char kind = a.dtype[1];
  const int width = std::atoi(a.dtype.c_str() + 2);
  for (double v : ordered) {
    unsigned char raw[8];
    if (kind == 'f' && width == 8) std::memcpy(raw, &v, 8);
    else if (kind == 'f') { const float f = static_cast<float>(v); std::memcpy(raw, &f, 4); }
    else if (kind == 'i') { const std::int32_t x = static_cast<std::int32_t>(v); std::memcpy(raw, &x, 4); }
    else if (kind == 'u' && width == 4) { const std::uint32_t x = static_cast<std::uint32_t>(v); std::memcpy(raw, &x, 4); }
    else raw[0] = static_cast<unsigned char>(v);
    if (big) for (int k = 0; k < width / 2; ++k) std::swap(raw[k], raw[width - 1 - k]);
    out.append(reinterpret_cast<const char*>(raw), static_cast<std::size_t>(width));
  }
  return out;
}

// A zip archive of the arrays, each as NAME.npy, deflated or stored.
inline void write_npz(const std::filesystem::path& path, const std::vector<NpyOut>& arrays, bool compress) {
  std::vector<ZipOut> entries;
  for (const auto& a : arrays) {
    ZipOut e{a.name + ".npy", npy_bytes(a), {}, false};
    if (compress) {
      e.deflated = true;
      e.body.assign(compressBound(static_cast<uLong>(e.data.size())) + 64, '\0');
      z_stream z{};
      deflateInit2(&z, 6, Z_DEFLATED, -MAX_WBITS, 8, Z_DEFAULT_STRATEGY);
      z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(e.data.data()));
      z.avail_in = static_cast<uInt>(e.data.size());
      z.next_out = reinterpret_cast<Bytef*>(e.body.data());
      z.avail_out = static_cast<uInt>(e.body.size());
      ::deflate(&z, Z_FINISH);
      e.body.resize(z.total_out);
      deflateEnd(&z);
    }
    entries.push_back(std::move(e));
  }
  write_text(path, zip_bytes(entries));
}

}  // namespace tstn::test
