// Stanford PLY, ASCII and binary (both byte orders). Reads the `vertex` element's x, y, z and the
// `face` element's `vertex_indices` (or `vertex_index`) list; other elements and properties are
// skipped. Writes double coordinates so that a round trip is exact.
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "tstn/error.h"
#include "tstn/geometry/internal/mesh_formats.h"
#include "tstn/geometry/internal/text_parse.h"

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

bool host_is_little_endian() {
  const uint16_t probe = 1;
  unsigned char first;
  std::memcpy(&first, &probe, 1);
  return first == 1;
}

}  // namespace

MeshFile parse_ply(std::string_view bytes, const std::string& file) {
  LineReader reader(bytes);
  std::string_view line;
  std::vector<std::string_view> tokens;
  auto fail_at = [&](long lineno, const std::string& what, const std::string& hint = "") {
    throw InvalidInput(what, {file, lineno}, hint);
  };

  if (!reader.next(line) || line.substr(0, 3) != "ply") {
    fail_at(1, "not a PLY file: the first line must be 'ply'");
  }
  Encoding encoding = Encoding::kAscii;
  bool have_format = false;
  std::vector<Element> elements;
  bool ended = false;
  while (reader.next(line)) {
    const long lineno = reader.line_number();
    split_tokens(line, tokens);
    if (tokens.empty()) continue;
    const std::string_view key = tokens[0];
    if (key == "format") {
      if (tokens.size() < 2) fail_at(lineno, "format line names no format");
      if (tokens[1] == "ascii") encoding = Encoding::kAscii;
      else if (tokens[1] == "binary_little_endian") encoding = Encoding::kLittle;
      else if (tokens[1] == "binary_big_endian") encoding = Encoding::kBig;
      else fail_at(lineno, "unknown PLY format '" + std::string(tokens[1]) + "'");
      have_format = true;
    } else if (key == "comment" || key == "obj_info") {
      continue;
    } else if (key == "element") {
      std::size_t count;
      if (tokens.size() != 3 || !parse_int(tokens[2], count)) {
        fail_at(lineno, "malformed element line, expected 'element <name> <count>'");
      }
      elements.push_back({std::string(tokens[1]), count, {}, lineno});
    } else if (key == "property") {
      if (elements.empty()) fail_at(lineno, "property line before any element line");
      Property p;
      if (tokens.size() == 5 && tokens[1] == "list") {
        p.is_list = true;
        if (!parse_type(tokens[2], p.count_type) || !parse_type(tokens[3], p.type)) {
          fail_at(lineno, "unknown property type in list property");
        }
        p.name = std::string(tokens[4]);
      } else if (tokens.size() == 3) {
        if (!parse_type(tokens[1], p.type)) {
          fail_at(lineno, "unknown property type '" + std::string(tokens[1]) + "'");
        }
        p.name = std::string(tokens[2]);
      } else {
        fail_at(lineno, "malformed property line");
      }
      elements.back().properties.push_back(p);
    } else if (key == "end_header") {
      ended = true;
      break;
    } else {
      fail_at(lineno, "unexpected header line '" + std::string(key) + "'");
    }
  }
  if (!ended) {
    fail_at(reader.line_number(), "the header has no end_header line",
            "the file is truncated or not a PLY file");
  }
  if (!have_format) fail_at(reader.line_number(), "the header has no format line");

  MeshFile out;
  std::vector<double> coords;
  std::vector<int> tris;
  std::vector<double> values;
  const bool swap = (encoding == Encoding::kLittle) != host_is_little_endian();
  BinaryCursor cursor(bytes, reader.position(), swap);

  for (const Element& element : elements) {
    int ix = -1, iy = -1, iz = -1, ilist = -1;
    for (std::size_t k = 0; k < element.properties.size(); ++k) {
      const Property& p = element.properties[k];
      if (element.name == "vertex" && !p.is_list) {
        if (p.name == "x") ix = static_cast<int>(k);
        if (p.name == "y") iy = static_cast<int>(k);
        if (p.name == "z") iz = static_cast<int>(k);
      }
      if (element.name == "face" && p.is_list &&
          (p.name == "vertex_indices" || p.name == "vertex_index")) {
        ilist = static_cast<int>(k);
      }
    }
    if (element.name == "vertex" && (ix < 0 || iy < 0 || iz < 0)) {
      fail_at(element.header_line, "the vertex element lacks an x, y or z property");
    }
    if (element.name == "face" && ilist < 0) {
      fail_at(element.header_line, "the face element has no vertex_indices list");
    }
    for (std::size_t i = 0; i < element.count; ++i) {
      long lineno = -1;
      auto item = [&] {
        return element.name + " " + std::to_string(i) + " of " + std::to_string(element.count);
      };
      auto truncated = [&] {
        throw InvalidInput(item() + ": the data ends early", {file, lineno},
                           "the file is truncated");
      };
      std::size_t token = 0;
      if (encoding == Encoding::kAscii) {
        if (!reader.next(line)) truncated();
        lineno = reader.line_number();
        split_tokens(line, tokens);
      }
      auto next_value = [&](Type type) {
        double v = 0.0;
        if (encoding == Encoding::kAscii) {
          if (token >= tokens.size()) {
            fail_at(lineno, item() + ": the line has too few values");
          }
          if (!parse_double(tokens[token], v)) {
            fail_at(lineno, item() + ": '" + std::string(tokens[token]) + "' is not a number");
          }
          ++token;
        } else if (!cursor.read(type, v)) {
          truncated();
        }
        return v;
      };
      values.clear();
      std::vector<int> corners;
      for (std::size_t k = 0; k < element.properties.size(); ++k) {
        const Property& p = element.properties[k];
        if (!p.is_list) {
          values.push_back(next_value(p.type));
          continue;
        }
        values.push_back(0.0);
        const double n = next_value(p.count_type);
        if (n < 0 || n > 1e6 || n != static_cast<double>(static_cast<long>(n))) {
          fail_at(lineno, item() + ": invalid list length " + std::to_string(n));
        }
        for (long c = 0; c < static_cast<long>(n); ++c) {
          const double index = next_value(p.type);
          if (static_cast<int>(k) == ilist) corners.push_back(static_cast<int>(index));
        }
      }
      if (element.name == "vertex") {
        const double xyz[3] = {values[ix], values[iy], values[iz]};
        for (double c : xyz) {
          if (!std::isfinite(c)) {
            fail_at(lineno, "vertex " + std::to_string(i) + " has a NaN or infinite coordinate",
                    "repair or re-export the mesh");
          }
          coords.push_back(c);
        }
      } else if (element.name == "face") {
        if (corners.size() < 3) {
          fail_at(lineno, item() + " has " + std::to_string(corners.size()) +
                              " corner(s), expected 3 or more");
        }
        const long nv = static_cast<long>(coords.size() / 3);
        for (int c : corners) {
          if (c < 0 || c >= nv) {
            fail_at(lineno, item() + " uses vertex " + std::to_string(c) + " but the file has " +
                                std::to_string(nv) + " vertices",
                    "face indices must lie in [0, #V)");
          }
        }
        if (corners.size() > 3) ++out.polygons_split;
        triangulate_fan(corners, corners.size(), [&](int a, int b, int c) {
          tris.insert(tris.end(), {a, b, c});
        });
      }
    }
  }

  const Eigen::Index nv = static_cast<Eigen::Index>(coords.size() / 3);
  out.file_vertices = nv;
  out.mesh.V = Eigen::Map<const Vertices>(coords.data(), nv, 3);
  out.mesh.F = Eigen::Map<const Faces>(tris.data(), static_cast<Eigen::Index>(tris.size() / 3), 3);
  return out;
}

std::string format_ply(const Mesh& mesh, PlyEncoding encoding) {
  std::string out = "ply\nformat ";
  out += encoding == PlyEncoding::kAscii ? "ascii" : "binary_little_endian";
  out += " 1.0\ncomment written by tstn\nelement vertex ";
  append_int(out, mesh.V.rows());
  out += "\nproperty double x\nproperty double y\nproperty double z\nelement face ";
  append_int(out, mesh.F.rows());
  out += "\nproperty list uchar int vertex_indices\nend_header\n";
  if (encoding == PlyEncoding::kAscii) {
    for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) {
      for (int k = 0; k < 3; ++k) {
        if (k) out += ' ';
        append_double(out, mesh.V(v, k));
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
  const bool swap = !host_is_little_endian();
  auto put = [&](const void* data, std::size_t n) {
    unsigned char raw[8];
    std::memcpy(raw, data, n);
    if (swap) {
      for (std::size_t i = 0; i < n / 2; ++i) std::swap(raw[i], raw[n - 1 - i]);
    }
    out.append(reinterpret_cast<const char*>(raw), n);
  };
  out.reserve(out.size() + static_cast<std::size_t>(mesh.V.rows()) * 24 +
              static_cast<std::size_t>(mesh.F.rows()) * 13);
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) {
    for (int k = 0; k < 3; ++k) {
      const double value = mesh.V(v, k);
      put(&value, 8);
    }
  }
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    const uint8_t three = 3;
    put(&three, 1);
    for (int k = 0; k < 3; ++k) {
      const int32_t index = mesh.F(f, k);
      put(&index, 4);
    }
  }
  return out;
}

}  // namespace tstn::geometry::internal
