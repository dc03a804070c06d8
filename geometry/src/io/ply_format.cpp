// Stanford PLY, ASCII and binary (both byte orders). Reads the `vertex` element's x, y, z (and nx,
// ny, nz when all three are there) and the `face` element's `vertex_indices` (or `vertex_index`)
// list; other elements and properties are skipped. Writes double coordinates so that a round trip is exact.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "tstn/geometry/core/error.h"
#include "mesh_formats.h"
#include "tstn/geometry/core/internal/text_parse.h"

namespace tstn::geometry::internal {
namespace {

enum class Type { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

bool parse_type(std::string_view name, Type& type) {
  if (name == "char" || name == "int8") type = Type::kInt8;
  else if (name == "uchar" || name == "uint8") type = Type::kUint8;
  else if (name == "short" || name == "int16") type = Type::kInt16;
  else if (name == "ushort" || name == "uint16") type = Type::kUint16;
  else if (name == "int" || name == "int32") type = Type::kInt32;
  else if (name == "uint" || name == "uint32") type = Type::kUint32;
  else if (name == "float" || name == "float32") type = Type::kFloat32;
  else if (name == "double" || name == "float64") type = Type::kFloat64;
  else return false;
  return true;
}

std::size_t type_size(Type type) {
  switch (type) {
    case Type::kInt8: case Type::kUint8: return 1;
    case Type::kInt16: case Type::kUint16: return 2;
    case Type::kInt32: case Type::kUint32: case Type::kFloat32: return 4;
    case Type::kFloat64: return 8;
  }
  return 0;
}

struct Property {
  std::string name;
  Type type = Type::kFloat32;
  bool is_list = false;
  Type count_type = Type::kUint8;
};

struct Element {
  std::string name;
  std::size_t count = 0;
  std::vector<Property> properties;
  long header_line = 0;
};

enum class Encoding { kAscii, kLittle, kBig };

// Reads binary values of any PLY type as double, checking for the end of the data.
class BinaryCursor {
 public:
  BinaryCursor(std::string_view bytes, std::size_t pos, bool swap)
      : bytes_(bytes), pos_(pos), swap_(swap) {}
  bool read(Type type, double& value) {
    const std::size_t n = type_size(type);
    if (pos_ + n > bytes_.size()) return false;
    unsigned char raw[8];
    std::memcpy(raw, bytes_.data() + pos_, n);
    pos_ += n;
    if (swap_) {
      for (std::size_t i = 0; i < n / 2; ++i) std::swap(raw[i], raw[n - 1 - i]);
    }
    switch (type) {
      case Type::kInt8: { int8_t v; std::memcpy(&v, raw, 1); value = v; break; }
      case Type::kUint8: { uint8_t v; std::memcpy(&v, raw, 1); value = v; break; }
      case Type::kInt16: { int16_t v; std::memcpy(&v, raw, 2); value = v; break; }
      case Type::kUint16: { uint16_t v; std::memcpy(&v, raw, 2); value = v; break; }
      case Type::kInt32: { int32_t v; std::memcpy(&v, raw, 4); value = v; break; }
      case Type::kUint32: { uint32_t v; std::memcpy(&v, raw, 4); value = v; break; }
      case Type::kFloat32: { float v; std::memcpy(&v, raw, 4); value = v; break; }
      case Type::kFloat64: { double v; std::memcpy(&v, raw, 8); value = v; break; }
    }
    return true;
  }
  std::size_t position() const { return pos_; }

 private:
  std::string_view bytes_;
  std::size_t pos_;
  bool swap_;
};

struct Header {
  Encoding encoding = Encoding::kAscii;
  std::vector<Element> elements;
};

// Which properties of an element tstn reads: the vertex's x, y, z, its normal's nx, ny, nz and the
// face's index list.
struct Columns {
  int x = -1, y = -1, z = -1, list = -1;
  int nx = -1, ny = -1, nz = -1;
  bool normals() const { return nx >= 0 && ny >= 0 && nz >= 0; }
};

// A reader of one file: the header, then each element's items, in order.
class PlyParser {
 public:
  PlyParser(std::string_view bytes, const std::string& file) : bytes_(bytes), reader_(bytes), file_(file) {}

  MeshFile parse() {
    read_header();
    const bool swap = (header_.encoding == Encoding::kLittle) != host_is_little_endian();
    BinaryCursor cursor(bytes_, reader_.position(), swap);
    for (const Element& element : header_.elements) read_element(element, cursor);
    const Eigen::Index nv = static_cast<Eigen::Index>(coords_.size() / 3);
    out_.file_vertices = nv;
    // Each staging buffer is freed once its matrix is filled, and the result is moved out: peak
    // memory stays near the file plus one copy of the mesh (docs/reliability.md).
    out_.mesh.V = Eigen::Map<const Vertices>(coords_.data(), nv, 3);
    std::vector<double>().swap(coords_);
    out_.mesh.F = Eigen::Map<const Faces>(tris_.data(), static_cast<Eigen::Index>(tris_.size() / 3), 3);
    std::vector<int>().swap(tris_);
    if (!normals_.empty()) out_.normals = Eigen::Map<const Vertices>(normals_.data(), nv, 3);
    return std::move(out_);
  }

 private:
  [[noreturn]] void fail_at(long lineno, const std::string& what, const std::string& hint = "") const {
    throw InvalidInput(what, {file_, lineno}, hint);
  }

  void read_header() {
    std::string_view line;
    if (!reader_.next(line) || line.substr(0, 3) != "ply") fail_at(1, "not a PLY file: the first line must be 'ply'");
    bool have_format = false, ended = false;
    while (!ended && reader_.next(line)) {
      split_tokens(line, tokens_);
      if (!tokens_.empty()) read_header_line(reader_.line_number(), have_format, ended);
    }
    if (!ended) {
      fail_at(reader_.line_number(), "the header has no end_header line", "the file is truncated or not a PLY file");
    }
    if (!have_format) fail_at(reader_.line_number(), "the header has no format line");
  }

  void read_header_line(long lineno, bool& have_format, bool& ended) {
    const std::string_view key = tokens_[0];
    if (key == "format") {
      if (tokens_.size() < 2) fail_at(lineno, "format line names no format");
      if (tokens_[1] == "ascii") header_.encoding = Encoding::kAscii;
      else if (tokens_[1] == "binary_little_endian") header_.encoding = Encoding::kLittle;
      else if (tokens_[1] == "binary_big_endian") header_.encoding = Encoding::kBig;
      else fail_at(lineno, "unknown PLY format '" + printable(tokens_[1]) + "'");
      have_format = true;
    } else if (key == "comment" || key == "obj_info") {
      return;
    } else if (key == "element") {
      std::size_t count;
      if (tokens_.size() != 3 || !parse_int(tokens_[2], count)) {
        fail_at(lineno, "malformed element line, expected 'element <name> <count>'");
      }
      header_.elements.push_back({std::string(tokens_[1]), count, {}, lineno});
    } else if (key == "property") {
      if (header_.elements.empty()) fail_at(lineno, "property line before any element line");
      header_.elements.back().properties.push_back(read_property(lineno));
    } else if (key == "end_header") {
      ended = true;
    } else {
      fail_at(lineno, "unexpected header line '" + printable(key) + "'");
    }
  }

  Property read_property(long lineno) const {
    Property p;
    if (tokens_.size() == 5 && tokens_[1] == "list") {
      p.is_list = true;
      if (!parse_type(tokens_[2], p.count_type) || !parse_type(tokens_[3], p.type)) {
        fail_at(lineno, "unknown property type in list property");
      }
      p.name = std::string(tokens_[4]);
    } else if (tokens_.size() == 3) {
      if (!parse_type(tokens_[1], p.type)) fail_at(lineno, "unknown property type '" + printable(tokens_[1]) + "'");
      p.name = std::string(tokens_[2]);
    } else {
      fail_at(lineno, "malformed property line");
    }
    return p;
  }

  Columns columns(const Element& element) const {
    Columns c;
    for (std::size_t k = 0; k < element.properties.size(); ++k) {
      const Property& p = element.properties[k];
      if (element.name == "vertex" && !p.is_list) {
        if (p.name == "x") c.x = static_cast<int>(k);
        if (p.name == "y") c.y = static_cast<int>(k);
        if (p.name == "z") c.z = static_cast<int>(k);
        if (p.name == "nx") c.nx = static_cast<int>(k);
        if (p.name == "ny") c.ny = static_cast<int>(k);
        if (p.name == "nz") c.nz = static_cast<int>(k);
      }
      if (element.name == "face" && p.is_list && (p.name == "vertex_indices" || p.name == "vertex_index")) {
        c.list = static_cast<int>(k);
      }
    }
    if (element.name == "vertex" && (c.x < 0 || c.y < 0 || c.z < 0)) {
      fail_at(element.header_line, "the vertex element lacks an x, y or z property");
    }
    if (element.name == "face" && c.list < 0) fail_at(element.header_line, "the face element has no vertex_indices list");
    return c;
  }

  void read_element(const Element& element, BinaryCursor& cursor) {
    const Columns c = columns(element);
    // In binary, an item without properties takes no bytes: however many the header declares (2^64 - 1
    // once made this loop run for ever), there is nothing to read.
    if (header_.encoding != Encoding::kAscii && element.properties.empty()) return;
    // Reserve what the header declares, up to what the bytes left can hold (an item takes at least
    // one byte), so that the buffers do not grow by doubling past the mesh's size.
    const std::size_t most = std::min(element.count, bytes_.size());
    if (element.name == "vertex") coords_.reserve(3 * most);
    if (element.name == "face") tris_.reserve(3 * std::min(most, bytes_.size() / 4));
    for (std::size_t i = 0; i < element.count; ++i) {
      element_ = &element;
      index_ = i;
      read_item(element, c, cursor);
      if (element.name == "vertex") add_vertex(c, i);
      else if (element.name == "face") add_face();
    }
  }

  // "vertex 3 of 8", built only for a message.
  std::string item() const {
    return element_->name + " " + std::to_string(index_) + " of " + std::to_string(element_->count);
  }

  [[noreturn]] void truncated() const {
    throw InvalidInput(item() + ": the data ends early", {file_, lineno_}, "the file is truncated");
  }

  // The next value of the current item, from its text line or the binary data.
  double next_value(Type type, BinaryCursor& cursor) {
    double v = 0.0;
    if (header_.encoding == Encoding::kAscii) {
      if (token_ >= tokens_.size()) fail_at(lineno_, item() + ": the line has too few values");
      if (!parse_double(tokens_[token_], v)) {
        fail_at(lineno_, item() + ": '" + printable(tokens_[token_]) + "' is not a number");
      }
      ++token_;
    } else if (!cursor.read(type, v)) {
      truncated();
    }
    return v;
  }

  // Every property of one item into values_ (a list as 0), the index list's entries into corners_.
  void read_item(const Element& element, const Columns& c, BinaryCursor& cursor) {
    lineno_ = -1;
    token_ = 0;
    if (header_.encoding == Encoding::kAscii) {
      std::string_view line;
      if (!reader_.next(line)) truncated();
      lineno_ = reader_.line_number();
      split_tokens(line, tokens_);
    }
    values_.clear();
    corners_.clear();
    for (std::size_t k = 0; k < element.properties.size(); ++k) {
      const Property& p = element.properties[k];
      if (!p.is_list) {
        values_.push_back(next_value(p.type, cursor));
        continue;
      }
      values_.push_back(0.0);
      const double n = next_value(p.count_type, cursor);
      if (!(n >= 0 && n <= 1e6) || n != std::floor(n)) {  // NaN too (found by fuzz_ply: its cast was UB)
        fail_at(lineno_, item() + ": invalid list length " + std::to_string(n));
      }
      for (long k2 = 0; k2 < static_cast<long>(n); ++k2) {
        const double index = next_value(p.type, cursor);
        if (static_cast<int>(k) != c.list) continue;
        // A float index was once truncated (2.7 became 2) or wrapped to -2147483648.
        if (index != std::floor(index) || std::abs(index) > 2147483647.0) {
          fail_at(lineno_, item() + ": the vertex index " + std::to_string(index) + " is not a whole number in range");
        }
        corners_.push_back(static_cast<int>(index));
      }
    }
  }

  void add_vertex(const Columns& c, std::size_t i) {
    const double xyz[3] = {values_[static_cast<std::size_t>(c.x)], values_[static_cast<std::size_t>(c.y)],
                           values_[static_cast<std::size_t>(c.z)]};
    for (double v : xyz) {
      if (!std::isfinite(v)) {
        fail_at(lineno_, "vertex " + std::to_string(i) + " has a NaN or infinite coordinate", "repair or re-export the mesh");
      }
      coords_.push_back(v);
    }
    if (!c.normals()) return;
    for (int k : {c.nx, c.ny, c.nz}) {
      const double v = values_[static_cast<std::size_t>(k)];
      if (!std::isfinite(v)) {
        fail_at(lineno_, "vertex " + std::to_string(i) + " has a NaN or infinite normal", "repair or re-export the file");
      }
      normals_.push_back(v);
    }
  }

  void add_face() {
    if (corners_.size() < 3) {
      fail_at(lineno_, item() + " has " + std::to_string(corners_.size()) + " corner(s), expected 3 or more");
    }
    const long nv = static_cast<long>(coords_.size() / 3);
    for (int c : corners_) {
      if (c < 0 || c >= nv) {
        fail_at(lineno_, item() + " uses vertex " + std::to_string(c) + " but the file has " + std::to_string(nv) +
                             " vertices",
                "face indices must lie in [0, #V)");
      }
    }
    if (corners_.size() > 3) ++out_.polygons_split;
    triangulate_fan(corners_, corners_.size(), [&](int a, int b, int c) { tris_.insert(tris_.end(), {a, b, c}); });
  }

  std::string_view bytes_;
  LineReader reader_;
  const std::string& file_;
  Header header_;
  std::vector<std::string_view> tokens_;
  // The item being read: its element and index, its line (ASCII; -1 in binary), its next token.
  const Element* element_ = nullptr;
  std::size_t index_ = 0;
  long lineno_ = -1;
  std::size_t token_ = 0;
  std::vector<double> values_;
  std::vector<int> corners_;
  MeshFile out_;
  std::vector<double> coords_;
  std::vector<double> normals_;
  std::vector<int> tris_;
};

}  // namespace

MeshFile parse_ply(std::string_view bytes, const std::string& file) { return PlyParser(bytes, file).parse(); }

std::string format_ply(const Mesh& mesh, const MeshWriteOptions& options) {
  const bool ascii = options.ply_encoding == PlyEncoding::kAscii;
  const bool colours = options.vertex_colours.rows() > 0;
  std::string out = "ply\nformat ";
  out += ascii ? "ascii" : "binary_little_endian";
  out += " 1.0\ncomment " + options.comment + "\nelement vertex ";
  append_int(out, mesh.V.rows());
  out += "\nproperty double x\nproperty double y\nproperty double z\n";
  if (colours) out += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  for (const VertexScalar& s : options.vertex_scalars) out += "property float " + s.name + "\n";
  out += "element face ";
  append_int(out, mesh.F.rows());
  out += "\nproperty list uchar int vertex_indices\nend_header\n";
  auto colour = [&](Eigen::Index v, int k) {
    return static_cast<std::uint8_t>(std::lround(255.0 * std::clamp(options.vertex_colours(v, k), 0.0, 1.0)));
  };
  if (ascii) {
    for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) {
      for (int k = 0; k < 3; ++k) {
        if (k) out += ' ';
        append_double(out, mesh.V(v, k));
      }
      for (int k = 0; colours && k < 3; ++k) {
        out += ' ';
        append_int(out, colour(v, k));
      }
      for (const VertexScalar& s : options.vertex_scalars) {
        out += ' ';
        append_double(out, static_cast<float>(s.values(v)));
      }
      out += '\n';
    }
    for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
      out += '3';
      for (int k = 0; k < 3; ++k) {
        out += ' ';
        append_int(out, mesh.F(f, k));
      }
      out += '\n';
    }
    return out;
  }
  out.reserve(out.size() + static_cast<std::size_t>(mesh.V.rows()) * (24 + (colours ? 3 : 0) + 4 * options.vertex_scalars.size()) +
              static_cast<std::size_t>(mesh.F.rows()) * 13);
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) {
    for (int k = 0; k < 3; ++k) {
      append_little_endian(out, static_cast<double>(mesh.V(v, k)));
    }
    for (int k = 0; colours && k < 3; ++k) {
      append_little_endian(out, static_cast<std::uint8_t>(colour(v, k)));
    }
    for (const VertexScalar& s : options.vertex_scalars) {
      append_little_endian(out, static_cast<float>(s.values(v)));
    }
  }
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    append_little_endian(out, std::uint8_t{3});
    for (int k = 0; k < 3; ++k) append_little_endian(out, static_cast<std::int32_t>(mesh.F(f, k)));
  }
  return out;
}

}  // namespace tstn::geometry::internal
