#include "tstn/geometry/io/npz.h"

#include <zlib.h>

#include <algorithm>
#include <charconv>
#include <cstring>
#include <limits>
#include <map>

#include "tstn/geometry/core/error.h"
#include "tstn/geometry/core/internal/read_file.h"
#include "tstn/geometry/core/internal/zip_directory.h"

namespace tstn::geometry {
namespace {

using internal::le16;
using internal::le32;

// Inflates a raw deflate stream that declares `declared` bytes. The output grows with what the data
// really inflates to, never with the declaration (a 10 KB file once declared 1.5 GiB and got it up
// front); more than declared, or a stream that ends short, is corrupt. With `limit` below the
// declared size, inflating stops after the first `limit` bytes (a prefix: the stream's end is not
// checked).
std::string inflate_entry(const char* in, std::size_t size, std::uint64_t declared, const std::string& what,
                          const std::string& file, std::uint64_t limit = std::numeric_limits<std::uint64_t>::max()) {
  const bool prefix = limit < declared;
  z_stream z{};
  if (inflateInit2(&z, -MAX_WBITS) != Z_OK) throw InvalidInput("zlib could not start", {file});
  struct End {
    z_stream& z;
    ~End() { inflateEnd(&z); }
  } end{z};
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(in));
  z.avail_in = static_cast<uInt>(size);
  std::string out;
  out.reserve(static_cast<std::size_t>(
      std::min({declared, limit, 4 * static_cast<std::uint64_t>(size) + (1u << 20)})));
  char chunk[1 << 16];
  int rc = Z_OK;
  while (rc != Z_STREAM_END) {
    z.next_out = reinterpret_cast<Bytef*>(chunk);
    z.avail_out = sizeof chunk;
    rc = inflate(&z, Z_NO_FLUSH);
    if (rc != Z_OK && rc != Z_STREAM_END) break;
    out.append(chunk, sizeof chunk - z.avail_out);
    if (prefix && out.size() >= limit) {
      out.resize(static_cast<std::size_t>(limit));
      return out;
    }
    if (out.size() > declared) break;
    if (rc == Z_OK && z.avail_in == 0 && z.avail_out != 0) break;  // input used up before the end
  }
  if (rc != Z_STREAM_END || out.size() != declared) {
    throw InvalidInput(what + " does not inflate to its declared " + std::to_string(declared) +
                       " bytes (corrupt deflate data)", {file});
  }
  return out;
}

// The value of `key` in a Python dict literal such as "{'descr': '<f8', 'shape': (3, 4), }".
std::string dict_value(const std::string& header, const std::string& key, const std::string& where) {
  const std::size_t k = header.find("'" + key + "'");
  if (k == std::string::npos) throw InvalidInput("the .npy header has no '" + key + "'", {where});
  std::size_t v = header.find(':', k);
  if (v == std::string::npos) throw InvalidInput("malformed .npy header", {where});
  ++v;
  while (v < header.size() && header[v] == ' ') ++v;
  std::size_t end = v;
  if (header[v] == '\'') {
    end = header.find('\'', v + 1);
    return header.substr(v + 1, end - v - 1);
  }
  if (header[v] == '(') {
    end = header.find(')', v);
    return header.substr(v, end - v + 1);
  }
  while (end < header.size() && header[end] != ',' && header[end] != '}') ++end;
  return header.substr(v, end - v);
}

}  // namespace

std::int64_t NpyArray::size() const {
  std::int64_t n = 1;
  for (auto d : shape) n *= d;
  return n;
}

std::string NpyArray::shape_string() const {
  std::string s = "(";
  for (std::size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
  return s + (shape.size() == 1 ? ",)" : ")");
}

namespace {

// The header's dictionary text and where the data starts.
struct NpyHeader {
  std::string text;
  std::size_t data = 0;
};

NpyHeader npy_header(const std::string& b, const std::string& where) {
  if (b.size() < 10 || b.compare(0, 6, "\x93NUMPY") != 0) throw InvalidInput("not a .npy array (bad magic)", {where});
  const int major = static_cast<unsigned char>(b[6]);
  std::size_t header_len, header_start;
  if (major == 1) {
    header_len = le16(b, 8);
    header_start = 10;
  } else if (major == 2 || major == 3) {
    if (b.size() < 12) throw InvalidInput("truncated .npy header", {where});
    header_len = le32(b, 8);
    header_start = 12;
  } else {
    throw InvalidInput(".npy version " + std::to_string(major) + " is not supported", {where});
  }
  if (header_start + header_len > b.size()) throw InvalidInput("truncated .npy header", {where});
  return {b.substr(header_start, header_len), header_start + header_len};
}

// "(3, 4)" to {3, 4}.
std::vector<std::int64_t> parse_shape(const std::string& shape, const std::string& where) {
  std::vector<std::int64_t> out;
  for (std::size_t i = 1; i < shape.size();) {
    while (i < shape.size() && (shape[i] == ' ' || shape[i] == ',')) ++i;
    if (i >= shape.size() || shape[i] == ')') break;
    std::size_t j = i;
    while (j < shape.size() && std::isdigit(static_cast<unsigned char>(shape[j]))) ++j;
    if (j == i) throw InvalidInput("malformed .npy shape " + shape, {where});
    std::int64_t extent = 0;
    const auto r = std::from_chars(shape.data() + i, shape.data() + j, extent);
    if (r.ec != std::errc()) throw InvalidInput("the .npy shape " + shape + " has an extent too large for int64", {where});
    out.push_back(extent);
    i = j;
  }
  return out;
}

// One element of kind f, i, u or b and `width` bytes, in host order already.
double element_value(char kind, int width, const unsigned char* raw) {
  double v = 0;
  switch (kind) {
    case 'f': {
      if (width == 4) { float f; std::memcpy(&f, raw, 4); v = f; }
      else { std::memcpy(&v, raw, 8); }
      break;
    }
    case 'i': {
      if (width == 1) { int8_t x; std::memcpy(&x, raw, 1); v = x; }
      else if (width == 2) { int16_t x; std::memcpy(&x, raw, 2); v = x; }
      else if (width == 4) { int32_t x; std::memcpy(&x, raw, 4); v = x; }
      else { int64_t x; std::memcpy(&x, raw, 8); v = static_cast<double>(x); }
      break;
    }
    case 'u': {
      if (width == 1) v = raw[0];
      else if (width == 2) { uint16_t x; std::memcpy(&x, raw, 2); v = x; }
      else if (width == 4) { uint32_t x; std::memcpy(&x, raw, 4); v = x; }
      else { uint64_t x; std::memcpy(&x, raw, 8); v = static_cast<double>(x); }
      break;
    }
    default: v = raw[0] ? 1.0 : 0.0;
  }
  return v;
}

// Column-major values into row-major order.
void fortran_to_c_order(NpyArray& a) {
  const std::int64_t n = a.size();
  std::vector<double> c(a.values.size());
  const std::size_t dims = a.shape.size();
  std::vector<std::int64_t> idx(dims, 0);
  for (std::int64_t f = 0; f < n; ++f) {
    // idx is the multi-index of Fortran position f (first index fastest).
    std::int64_t row_major = 0;
    for (std::size_t d = 0; d < dims; ++d) row_major = row_major * a.shape[d] + idx[d];
    c[static_cast<std::size_t>(row_major)] = a.values[static_cast<std::size_t>(f)];
    for (std::size_t d = 0; d < dims; ++d) {
      if (++idx[d] < a.shape[d]) break;
      idx[d] = 0;
    }
  }
  a.values.swap(c);
}

}  // namespace

NpyArray parse_npy(const std::string& b, const std::string& where) { return parse_npy_rows(b, where, -1); }

NpyArray parse_npy_rows(const std::string& b, const std::string& where, std::int64_t max_rows) {
  const NpyHeader header = npy_header(b, where);
  NpyArray a;
  a.dtype = dict_value(header.text, "descr", where);
  const bool fortran = dict_value(header.text, "fortran_order", where).find("True") != std::string::npos;
  a.shape = parse_shape(dict_value(header.text, "shape", where), where);
  // In C order the first rows are a prefix of the data; in Fortran order they are not, so the whole
  // array is read and trimmed below.
  if (max_rows >= 0 && !a.shape.empty() && !fortran) a.shape[0] = std::min(a.shape[0], max_rows);
  if (a.dtype.size() < 3) throw InvalidInput("malformed dtype '" + a.dtype + "'", {where});
  const char order = a.dtype[0];
  const char kind = a.dtype[1];
  const int width = std::atoi(a.dtype.c_str() + 2);
  if (kind == 'U' || kind == 'S' || kind == 'O') {
    throw InvalidInput("dtype '" + a.dtype + "' (strings or Python objects) is not numeric", {where},
                       "save the array with a numeric dtype");
  }
  const bool ok = (kind == 'f' && (width == 4 || width == 8)) || ((kind == 'i' || kind == 'u') &&
                  (width == 1 || width == 2 || width == 4 || width == 8)) || (kind == 'b' && width == 1);
  if (!ok) throw InvalidInput("unsupported dtype '" + a.dtype + "'", {where});
  const bool big = order == '>';
  // The element count, checked against the payload before anything is allocated; a product that
  // overflows is as short of data as any.
  std::int64_t n = 1;
  for (std::int64_t extent : a.shape) {
    if (extent != 0 && n > (std::numeric_limits<std::int64_t>::max() / width) / extent) {
      throw InvalidInput("the array's shape " + a.shape_string() + " is larger than any file", {where},
                         "the file is damaged");
    }
    n *= extent;
  }
  const std::size_t data = header.data;
  if (data > b.size() || static_cast<std::uint64_t>(n) * static_cast<std::uint64_t>(width) > b.size() - data) {
    throw InvalidInput("the array data is shorter than its shape " + a.shape_string() + " needs", {where},
                       "the file is truncated");
  }
  a.values.resize(static_cast<std::size_t>(n));
  for (std::int64_t i = 0; i < n; ++i) {
    unsigned char raw[8];
    std::memcpy(raw, b.data() + data + static_cast<std::size_t>(i * width), static_cast<std::size_t>(width));
    if (big) {
      for (int k = 0; k < width / 2; ++k) std::swap(raw[k], raw[width - 1 - k]);
    }
    a.values[static_cast<std::size_t>(i)] = element_value(kind, width, raw);
  }
  if (fortran && a.shape.size() > 1) fortran_to_c_order(a);
  if (max_rows >= 0 && !a.shape.empty() && a.shape[0] > max_rows) {
    std::int64_t row = 1;
    for (std::size_t k = 1; k < a.shape.size(); ++k) row *= a.shape[k];
    a.shape[0] = max_rows;
    a.values.resize(static_cast<std::size_t>(max_rows * row));
  }
  return a;
}

struct NpzFile::Data {
  std::filesystem::path path;
  std::string bytes;
  struct Entry {
    std::uint16_t method;
    std::uint64_t compressed, uncompressed, local_offset;
  };
  std::vector<std::string> order;
  std::map<std::string, Entry> entries;
};

NpzFile::NpzFile(const std::filesystem::path& path) : NpzFile(internal::read_file(path), path) {}

NpzFile::NpzFile(std::string bytes, const std::filesystem::path& path) : data_(std::make_unique<Data>()) {
  Data& d = *data_;
  d.path = path;
  d.bytes = std::move(bytes);
  const std::string& b = d.bytes;
  const std::string file = path.string();
  for (auto& e : internal::read_zip_directory(b, file, "an .npz file is a zip of .npy arrays; the file may be truncated")) {
    std::string name = std::move(e.name);
    if (name.size() > 4 && name.compare(name.size() - 4, 4, ".npy") == 0) name.resize(name.size() - 4);
    d.order.push_back(name);
    d.entries[name] = Data::Entry{e.method, e.compressed, e.uncompressed, e.local_offset};
  }
}

NpzFile::~NpzFile() = default;

const std::filesystem::path& NpzFile::path() const { return data_->path; }
std::vector<std::string> NpzFile::keys() const { return data_->order; }
bool NpzFile::contains(const std::string& key) const { return data_->entries.count(key) > 0; }

NpyArray NpzFile::array(const std::string& key) const { return leading_rows(key, -1); }

NpyArray NpzFile::leading_rows(const std::string& key, std::int64_t max_rows) const {
  const Data& d = *data_;
  const std::string file = d.path.string();
  const auto it = d.entries.find(key);
  if (it == d.entries.end()) {
    std::string have;
    for (const auto& k : d.order) have += (have.empty() ? "" : ", ") + k;
    throw InvalidInput("the archive has no key '" + key + "'", {file}, "its keys are: " + have);
  }
  const auto& e = it->second;
  const std::string& b = d.bytes;
  const internal::ZipEntry entry{key, e.method, e.compressed, e.uncompressed, e.local_offset};
  const std::size_t start = internal::zip_entry_data(b, entry, "the entry '" + key + "'", file);
  const std::string where = file + ":" + key;
  std::string raw;
  if (e.method == 0) {
    raw = b.substr(start, static_cast<std::size_t>(e.compressed));
  } else if (e.method == 8) {
    const char* in = b.data() + start;
    const auto size = static_cast<std::size_t>(e.compressed);
    const std::string what = "the entry '" + key + "'";
    std::uint64_t limit = std::numeric_limits<std::uint64_t>::max();
    if (max_rows >= 0) {
      // The header first (from a small prefix), then only the bytes of the rows asked for.
      const std::string head = inflate_entry(in, size, e.uncompressed, what, file, 1u << 20);
      const NpyHeader header = npy_header(head, where);
      const bool fortran = dict_value(header.text, "fortran_order", where).find("True") != std::string::npos;
      const std::vector<std::int64_t> shape = parse_shape(dict_value(header.text, "shape", where), where);
      if (!fortran && !shape.empty()) {
        // The dtype's width and the extents are checked when the rows are parsed; here a width of 8
        // and a product that saturates only bound how far to inflate.
        std::uint64_t row = 8;
        for (std::size_t k = 1; k < shape.size(); ++k) {
          const auto extent = static_cast<std::uint64_t>(std::max<std::int64_t>(shape[k], 0));
          row = extent != 0 && row > std::numeric_limits<std::uint64_t>::max() / extent ? std::numeric_limits<std::uint64_t>::max()
                                                                                       : row * extent;
        }
        const auto rows = static_cast<std::uint64_t>(max_rows);
        limit = rows != 0 && row > (std::numeric_limits<std::uint64_t>::max() - header.data) / rows
                    ? std::numeric_limits<std::uint64_t>::max()
                    : header.data + row * rows;
      }
    }
    // What an entry may inflate to: 64 MB, and beyond that 100 times its compressed bytes. Numeric
    // arrays of real data compress a few times; a 364 KB entry that inflated to 374 MB of zeros
    // took 798 MB (issue 29, defect 14).
    const std::uint64_t needed = std::min(e.uncompressed, limit);
    const std::uint64_t cap = (std::uint64_t{64} << 20) + 100 * std::uint64_t{size};
    if (needed > cap) {
      throw InvalidInput(what + " inflates to " + std::to_string(needed) + " bytes from " + std::to_string(size) +
                             " compressed, more than the 64 MB + 100:1 tstn allows an entry",
                         {file}, "a decompression bomb, or an array of mostly zeros: save it uncompressed (numpy.savez)");
    }
    raw = inflate_entry(in, size, e.uncompressed, what, file, limit);
  } else {
    throw InvalidInput("the entry '" + key + "' uses zip compression method " + std::to_string(e.method), {file},
                       "only stored and deflated entries are supported");
  }
  return parse_npy_rows(raw, where, max_rows);
}

namespace {
std::string expected_shape(std::initializer_list<Eigen::Index> dims) {
  std::string s = "(";
  bool first = true;
  for (auto d : dims) {
    s += (first ? "" : ", ") + (d < 0 ? std::string("any") : std::to_string(d));
    first = false;
  }
  return s + ")";
}
}  // namespace

Eigen::MatrixXd NpzFile::matrix(const std::string& key, Eigen::Index rows, Eigen::Index cols, std::int64_t max_rows) const {
  const NpyArray a = leading_rows(key, max_rows);
  const Eigen::Index r = a.shape.empty() ? 1 : a.shape[0];
  const Eigen::Index c = a.shape.size() < 2 ? 1 : a.shape[1];
  if (a.shape.size() > 2 || (rows >= 0 && r != rows) || (cols >= 0 && c != cols)) {
    throw InvalidInput("'" + key + "' has shape " + a.shape_string() + ", expected " + expected_shape({rows, cols}),
                       {data_->path.string()});
  }
  Eigen::MatrixXd m(r, c);
  for (Eigen::Index i = 0; i < r; ++i) {
    for (Eigen::Index j = 0; j < c; ++j) m(i, j) = a.values[static_cast<std::size_t>(i * c + j)];
  }
  return m;
}

Eigen::MatrixXd NpzFile::tensor3(const std::string& key, Eigen::Index d0, Eigen::Index d1, Eigen::Index d2) const {
  const NpyArray a = array(key);
  if (a.shape.size() != 3 || (d0 >= 0 && a.shape[0] != d0) || (d1 >= 0 && a.shape[1] != d1) ||
      (d2 >= 0 && a.shape[2] != d2)) {
    throw InvalidInput("'" + key + "' has shape " + a.shape_string() + ", expected " + expected_shape({d0, d1, d2}),
                       {data_->path.string()});
  }
  const Eigen::Index rows = a.shape[0] * a.shape[1], cols = a.shape[2];
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index i = 0; i < rows; ++i) {
    for (Eigen::Index j = 0; j < cols; ++j) m(i, j) = a.values[static_cast<std::size_t>(i * cols + j)];
  }
  return m;
}

}  // namespace tstn::geometry
