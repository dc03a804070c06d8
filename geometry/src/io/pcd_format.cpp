// PCL's PCD format: a text header (VERSION, FIELDS, SIZE, TYPE, COUNT, WIDTH, HEIGHT, VIEWPOINT,
// POINTS, DATA), then the points as text lines, packed binary records, or LZF-compressed columns
// (binary_compressed: two uint32 sizes, then the compressed bytes of every field's column in turn).
#include "tstn/geometry/io/point_cloud_io.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "tstn/geometry/core/error.h"
#include "tstn/geometry/core/internal/read_file.h"
#include "tstn/geometry/core/internal/text_parse.h"

namespace tstn::geometry {
namespace {

using internal::LineReader;
using internal::parse_double;
using internal::parse_int;
using internal::printable;
using internal::split_tokens;

struct Field {
  std::string name;
  std::size_t size = 4;
  char type = 'F';         // F float, I signed, U unsigned
  std::size_t count = 1;
  std::size_t offset = 0;  // in a binary record
};

enum class Data { kAscii, kBinary, kCompressed };

// LZF's largest expansion: a 3-byte back reference copies 264 bytes.
constexpr std::size_t kLzfMaxRatio = 88;

struct Header {
  std::vector<Field> fields;
  std::size_t points = 0;
  std::size_t record = 0;  // bytes of one binary point
  Data data = Data::kAscii;
  long data_line = 0;
};

// Decompresses LZF (Lehmann's liblzf format, which PCL uses) into exactly `out.size()` bytes.
bool lzf_decompress(std::string_view in, std::vector<unsigned char>& out) {
  std::size_t ip = 0, op = 0;
  while (ip < in.size()) {
    const unsigned ctrl = static_cast<unsigned char>(in[ip++]);
    if (ctrl < 32) {  // a literal run of ctrl + 1 bytes
      const std::size_t n = ctrl + 1;
      if (ip + n > in.size() || op + n > out.size()) return false;
      std::memcpy(out.data() + op, in.data() + ip, n);
      ip += n;
      op += n;
      continue;
    }
    std::size_t n = ctrl >> 5;  // a back reference
    if (n == 7) {
      if (ip >= in.size()) return false;
      n += static_cast<unsigned char>(in[ip++]);
    }
    n += 2;
    if (ip >= in.size()) return false;
    const std::size_t back = ((ctrl & 0x1fu) << 8) + static_cast<unsigned char>(in[ip++]) + 1;
    if (back > op || op + n > out.size()) return false;
    for (std::size_t k = 0; k < n; ++k, ++op) out[op] = out[op - back];  // may overlap: byte by byte
  }
  return op == out.size();
}

double read_binary(const unsigned char* p, const Field& f) {
  switch (f.type) {
    case 'F':
      if (f.size == 4) { float v; std::memcpy(&v, p, 4); return v; }
      { double v; std::memcpy(&v, p, 8); return v; }
    case 'I':
      if (f.size == 1) { int8_t v; std::memcpy(&v, p, 1); return v; }
      if (f.size == 2) { int16_t v; std::memcpy(&v, p, 2); return v; }
      if (f.size == 4) { int32_t v; std::memcpy(&v, p, 4); return v; }
      { int64_t v; std::memcpy(&v, p, 8); return static_cast<double>(v); }
    default:
      if (f.size == 1) { uint8_t v; std::memcpy(&v, p, 1); return v; }
      if (f.size == 2) { uint16_t v; std::memcpy(&v, p, 2); return v; }
      if (f.size == 4) { uint32_t v; std::memcpy(&v, p, 4); return v; }
      { uint64_t v; std::memcpy(&v, p, 8); return static_cast<double>(v); }
  }
}

class PcdParser {
 public:
  PcdParser(std::string_view bytes, const std::string& file) : bytes_(bytes), reader_(bytes), file_(file) {}

  PointCloudFile parse() {
    read_header();
    const int x = find("x"), y = find("y"), z = find("z");
    if (x < 0 || y < 0 || z < 0) fail(header_.data_line, "the cloud has no x, y and z fields", "PCD scans need XYZ points");
    columns_ = {x, y, z, find("normal_x"), find("normal_y"), find("normal_z")};
    normals_ = columns_[3] >= 0 && columns_[4] >= 0 && columns_[5] >= 0;
    check_points_fit();
    // Straight into the result, 24 bytes a point (48 with normals): a 6-byte "0 0 0" line is the
    // smallest point a file can hold, so memory stays within 4 x the file's size.
    out_.points.resize(static_cast<Eigen::Index>(header_.points), 3);
    if (normals_) out_.normals.resize(static_cast<Eigen::Index>(header_.points), 3);
    switch (header_.data) {
      case Data::kAscii: read_ascii(); break;
      case Data::kBinary: read_binary_records(); break;
      case Data::kCompressed: read_compressed(); break;
    }
    return collect();
  }

 private:
  [[noreturn]] void fail(long line, const std::string& what, const std::string& hint = "") const {
    throw InvalidInput(what, {file_, line}, hint);
  }

  int find(const std::string& name) const {
    for (std::size_t k = 0; k < header_.fields.size(); ++k) {
      if (header_.fields[k].name == name) return static_cast<int>(k);
    }
    return -1;
  }

  template <typename Int>
  Int whole(std::string_view token, long line, const char* what) const {
    Int v{};
    if (!parse_int(token, v)) fail(line, std::string(what) + " '" + printable(token) + "' is not a whole number");
    return v;
  }

  void read_header() {
    std::string_view line;
    std::vector<std::string_view> tokens;
    bool have_fields = false, have_points = false;
    std::size_t width = 0, height = 1;
    while (reader_.next(line)) {
      const long no = reader_.line_number();
      split_tokens(line, tokens);
      if (tokens.empty() || tokens[0][0] == '#') continue;
      const std::string_view key = tokens[0];
      const std::size_t n = tokens.size() - 1;
      if (key == "VERSION" || key == "VIEWPOINT") continue;
      if (key == "FIELDS" || key == "COLUMNS") {
        header_.fields.assign(n, Field{});
        for (std::size_t k = 0; k < n; ++k) header_.fields[k].name = std::string(tokens[k + 1]);
        have_fields = true;
      } else if (key == "SIZE" || key == "TYPE" || key == "COUNT") {
        if (!have_fields) fail(no, std::string(key) + " before FIELDS", "the header must list FIELDS first");
        if (n != header_.fields.size()) {
          fail(no, std::string(key) + " has " + std::to_string(n) + " entries for " +
                       std::to_string(header_.fields.size()) + " fields");
        }
        for (std::size_t k = 0; k < n; ++k) read_field_entry(key, tokens[k + 1], header_.fields[k], no);
      } else if (key == "WIDTH" && n == 1) {
        width = whole<std::size_t>(tokens[1], no, "WIDTH");
      } else if (key == "HEIGHT" && n == 1) {
        height = whole<std::size_t>(tokens[1], no, "HEIGHT");
      } else if (key == "POINTS" && n == 1) {
        header_.points = whole<std::size_t>(tokens[1], no, "POINTS");
        have_points = true;
      } else if (key == "DATA" && n == 1) {
        header_.data_line = no;
        if (tokens[1] == "ascii") header_.data = Data::kAscii;
        else if (tokens[1] == "binary") header_.data = Data::kBinary;
        else if (tokens[1] == "binary_compressed") header_.data = Data::kCompressed;
        else fail(no, "unknown DATA '" + printable(tokens[1]) + "'", "expected ascii, binary or binary_compressed");
        break;
      } else {
        fail(no, "unexpected header line '" + printable(line) + "'", "is this a PCD file?");
      }
    }
    if (header_.data_line == 0) fail(reader_.line_number(), "the header has no DATA line", "is this a PCD file?");
    if (!have_fields) fail(header_.data_line, "the header has no FIELDS line");
    if (!have_points) header_.points = width * height;
    for (Field& f : header_.fields) {
      f.offset = header_.record;
      header_.record += f.size * f.count;
    }
  }

  // The smallest bytes a point can take: a value and a separator per value in text, a record in
  // binary, and a record over LZF's largest expansion (a 3-byte back reference makes 264 bytes)
  // compressed. A count beyond what the file can hold is refused before it sizes anything (a 30 KB
  // compressed file declaring 30,000 points of 32 KB took 1,028 MB; issue 29, defect 13).
  void check_points_fit() const {
    const std::size_t data = bytes_.size() - std::min(bytes_.size(), reader_.position());
    std::size_t values = 0;
    for (const Field& f : header_.fields) values += f.count;
    std::size_t most = 0;
    switch (header_.data) {
      case Data::kAscii: most = data / (2 * values) + 1; break;  // the last line may lack its newline
      case Data::kBinary: most = header_.record ? data / header_.record : 0; break;
      case Data::kCompressed: most = header_.record ? (kLzfMaxRatio * data) / header_.record : 0; break;
    }
    if (header_.points > most) {
      fail(header_.data_line, "the header declares " + std::to_string(header_.points) +
                                  " points, more than the file can hold (" + std::to_string(data) + " bytes of data)",
           "the file is truncated or its header is wrong");
    }
  }

  void read_field_entry(std::string_view key, std::string_view token, Field& f, long no) const {
    if (key == "SIZE") {
      f.size = whole<std::size_t>(token, no, "SIZE");
      if (f.size != 1 && f.size != 2 && f.size != 4 && f.size != 8) fail(no, "field size " + printable(token) + " is not 1, 2, 4 or 8");
    } else if (key == "TYPE") {
      if (token.size() != 1 || (token[0] != 'F' && token[0] != 'I' && token[0] != 'U')) {
        fail(no, "field type '" + printable(token) + "' is not F, I or U");
      }
      f.type = token[0];
    } else {
      f.count = whole<std::size_t>(token, no, "COUNT");
      if (f.count == 0 || f.count > 4096) fail(no, "field count " + printable(token) + " is out of range");
    }
  }

  void check_float_sizes() const {
    for (const Field& f : header_.fields) {
      if (f.type == 'F' && f.size != 4 && f.size != 8) {
        fail(header_.data_line, "float field '" + f.name + "' has size " + std::to_string(f.size), "floats are 4 or 8 bytes");
      }
    }
  }

  void read_ascii() {
    check_float_sizes();
    std::string_view line;
    std::vector<std::string_view> tokens;
    std::size_t width = 0;
    for (const Field& f : header_.fields) width += f.count;
    for (std::size_t i = 0; i < header_.points; ++i) {
      do {
        if (!reader_.next(line)) fail(reader_.line_number(), "the data ends after " + std::to_string(i) + " of " +
                                                                   std::to_string(header_.points) + " points", "the file is truncated");
        split_tokens(line, tokens);
      } while (tokens.empty());
      const long no = reader_.line_number();
      if (tokens.size() != width) {
        fail(no, "point " + std::to_string(i) + " has " + std::to_string(tokens.size()) + " values, expected " + std::to_string(width));
      }
      for (int c = 0; c < (normals_ ? 6 : 3); ++c) {
        std::size_t at = 0;
        for (int k = 0; k < columns_[c]; ++k) at += header_.fields[static_cast<std::size_t>(k)].count;
        double v = 0.0;  // PCL writes invalid points as "nan", which parses as NaN
        if (!parse_double(tokens[at], v)) {
          fail(no, "point " + std::to_string(i) + ": '" + printable(tokens[at]) + "' is not a number");
        }
        set(i, c, v);
      }
    }
    // Points beyond the declared count were once dropped in silence (issue 29, defect 23).
    while (reader_.next(line)) {
      split_tokens(line, tokens);
      if (!tokens.empty()) {
        fail(reader_.line_number(), "the data holds more than the " + std::to_string(header_.points) +
                                        " points the header declares", "correct POINTS (and WIDTH, HEIGHT) in the header");
      }
    }
  }

  void set(std::size_t i, int c, double v) {
    const auto row = static_cast<Eigen::Index>(i);
    if (c < 3) out_.points(row, c) = v;
    else out_.normals(row, c - 3) = v;
  }

  void read_binary_records() {
    check_float_sizes();
    const std::size_t start = reader_.position();
    if (header_.record == 0 || start + header_.points * header_.record > bytes_.size()) {
      fail(header_.data_line, "the binary data holds fewer than the " + std::to_string(header_.points) + " points declared",
           "the file is truncated");
    }
    const auto* base = reinterpret_cast<const unsigned char*>(bytes_.data()) + start;
    for (std::size_t i = 0; i < header_.points; ++i) {
      for (int c = 0; c < (normals_ ? 6 : 3); ++c) {
        const Field& f = header_.fields[static_cast<std::size_t>(columns_[c])];
        set(i, c, read_binary(base + i * header_.record + f.offset, f));
      }
    }
  }

  void read_compressed() {
    check_float_sizes();
    std::size_t pos = reader_.position();
    if (pos + 8 > bytes_.size()) fail(header_.data_line, "the compressed data has no sizes", "the file is truncated");
    std::uint32_t packed = 0, unpacked = 0;
    std::memcpy(&packed, bytes_.data() + pos, 4);
    std::memcpy(&unpacked, bytes_.data() + pos + 4, 4);
    pos += 8;
    if (packed > bytes_.size() - pos) fail(header_.data_line, "the compressed data is shorter than its declared size", "the file is truncated");
    if (unpacked > kLzfMaxRatio * std::size_t{packed} + 8) {
      fail(header_.data_line, "the compressed data claims " + std::to_string(unpacked) + " bytes from " +
                                  std::to_string(packed) + ", more than LZF can expand to", "the file is damaged");
    }
    if (unpacked != header_.points * header_.record) {
      fail(header_.data_line, "the compressed data unpacks to " + std::to_string(unpacked) + " bytes, not the " +
                                  std::to_string(header_.points * header_.record) + " that the header's points take");
    }
    std::vector<unsigned char> raw(unpacked);
    if (!lzf_decompress(bytes_.substr(pos, packed), raw)) {
      fail(header_.data_line, "the compressed data is corrupt", "re-save the cloud, for example as DATA binary");
    }
    // Columns: field k's values for all points start at points * (its record offset).
    for (std::size_t i = 0; i < header_.points; ++i) {
      for (int c = 0; c < (normals_ ? 6 : 3); ++c) {
        const Field& f = header_.fields[static_cast<std::size_t>(columns_[c])];
        const std::size_t at = header_.points * f.offset + i * f.size * f.count;
        set(i, c, read_binary(raw.data() + at, f));
      }
    }
  }

  // The points with finite coordinates, moved up in place; a normal that is not finite is zero
  // (estimated later).
  PointCloudFile collect() {
    Eigen::Index kept = 0;
    const auto n = static_cast<Eigen::Index>(header_.points);
    for (Eigen::Index r = 0; r < n; ++r) {
      if (!out_.points.row(r).allFinite()) continue;
      out_.points.row(kept) = out_.points.row(r);
      if (normals_) {
        out_.normals.row(kept) = out_.normals.row(r);
        if (!out_.normals.row(kept).allFinite()) out_.normals.row(kept).setZero();
      }
      ++kept;
    }
    out_.dropped_points = n - kept;
    if (kept == 0) {
      fail(header_.data_line, "the cloud has no point with finite coordinates (" + std::to_string(header_.points) + " declared)",
           "check that the file holds a scan");
    }
    out_.points.conservativeResize(kept, 3);
    if (normals_) out_.normals.conservativeResize(kept, 3);
    return std::move(out_);
  }

  std::string_view bytes_;
  LineReader reader_;
  const std::string& file_;
  Header header_;
  std::array<int, 6> columns_{};
  bool normals_ = false;
  PointCloudFile out_;
};

}  // namespace

bool is_point_cloud_path(const std::filesystem::path& path) {
  return internal::lower_extension(path) == ".pcd";
}

PointCloudFile parse_pcd(std::string_view bytes, const std::string& name) { return PcdParser(bytes, name).parse(); }

PointCloudFile read_pcd(const std::filesystem::path& path) { return parse_pcd(internal::read_file(path), path.string()); }

}  // namespace tstn::geometry
