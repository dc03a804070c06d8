// STL, the format of 3D printing and of many scanners: binary (an 80-byte header, a triangle count,
// then 50 bytes a triangle) or ASCII (`solid ... facet normal ... outer loop vertex x y z ...`).
// STL stores every triangle's corners apart, so corners at the same position are welded into one
// vertex, in order of first appearance. Normals are ignored on reading and written per face.
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "mesh_formats.h"
#include "tstn/geometry/core/error.h"
#include "tstn/geometry/core/internal/text_parse.h"

namespace tstn::geometry::internal {
namespace {

// Corners welded by exact position.
class Welder {
 public:
  int add(const std::array<double, 3>& p) {
    const auto [it, inserted] = index_.emplace(p, static_cast<int>(points_.size()));
    if (inserted) points_.push_back(p);
    return it->second;
  }
  void triangle(const std::array<std::array<double, 3>, 3>& c) { corners_.insert(corners_.end(), {add(c[0]), add(c[1]), add(c[2])}); }
  MeshFile finish() {
    MeshFile out;
    out.mesh.V.resize(static_cast<Eigen::Index>(points_.size()), 3);
    for (std::size_t i = 0; i < points_.size(); ++i) {
      for (int k = 0; k < 3; ++k) out.mesh.V(static_cast<Eigen::Index>(i), k) = points_[i][static_cast<std::size_t>(k)];
    }
    out.mesh.F = Eigen::Map<const Faces>(corners_.data(), static_cast<Eigen::Index>(corners_.size() / 3), 3);
    out.file_vertices = static_cast<Eigen::Index>(corners_.size());
    return out;
  }

 private:
  std::map<std::array<double, 3>, int> index_;
  std::vector<std::array<double, 3>> points_;
  std::vector<int> corners_;
};

float read_float(const char* p) {
  float v;
  std::memcpy(&v, p, 4);
  return v;
}

MeshFile parse_binary(std::string_view bytes, std::uint32_t count, const std::string& file) {
  Welder w;
  for (std::uint32_t t = 0; t < count; ++t) {
    const char* p = bytes.data() + 84 + 50 * static_cast<std::size_t>(t) + 12;  // past the normal
    std::array<std::array<double, 3>, 3> c{};
    for (int k = 0; k < 9; ++k) c[static_cast<std::size_t>(k / 3)][static_cast<std::size_t>(k % 3)] = read_float(p + 4 * k);
    for (const auto& corner : c) {
      for (double v : corner) {
        if (!std::isfinite(v)) {
          throw InvalidInput("triangle " + std::to_string(t) + " has a NaN or infinite coordinate", {file},
                             "repair or re-export the mesh");
        }
      }
    }
    w.triangle(c);
  }
  return w.finish();
}

MeshFile parse_ascii(std::string_view text, const std::string& file) {
  Welder w;
  LineReader lines(text);
  std::string_view line;
  std::vector<std::string_view> tokens;
  std::array<std::array<double, 3>, 3> c{};
  int corners = 0;
  bool ended = false;
  while (lines.next(line)) {
    split_tokens(line, tokens);
    if (tokens.empty()) continue;
    const std::string word = ascii_lower(std::string(tokens[0]));
    const long at = lines.line_number();
    if (word == "vertex") {
      if (corners == 3) throw InvalidInput("a facet with more than 3 vertices", {file, at}, "STL holds triangles only");
      std::array<double, 3>& p = c[static_cast<std::size_t>(corners)];
      for (int k = 0; k < 3; ++k) {
        if (tokens.size() != 4 || !parse_double(tokens[static_cast<std::size_t>(k + 1)], p[static_cast<std::size_t>(k)]) ||
            !std::isfinite(p[static_cast<std::size_t>(k)])) {
          throw InvalidInput("expected 'vertex x y z' with three finite numbers, got '" + printable(line) + "'", {file, at});
        }
      }
      ++corners;
    } else if (word == "endfacet") {
      if (corners != 3) {
        throw InvalidInput("a facet with " + std::to_string(corners) + " vertices", {file, at}, "STL holds triangles only");
      }
      w.triangle(c);
      corners = 0;
    } else if (corners != 0 && (word == "facet" || word == "endsolid" || word == "solid")) {
      throw InvalidInput("'" + word + "' inside a facet with " + std::to_string(corners) + " vertices", {file, at},
                         "every facet ends with 'endfacet' after 3 vertices");
    } else if (word == "endsolid") {
      ended = true;  // another solid may follow: a multi-body file
    } else if (word == "solid") {
      ended = false;
    } else if (word != "facet" && word != "outer" && word != "endloop") {
      throw InvalidInput("unexpected '" + printable(tokens[0]) + "' in an ASCII STL", {file, at},
                         "check that the file is STL and not truncated");
    }
  }
  if (!ended) throw InvalidInput("the ASCII STL ends without 'endsolid'", {file, std::max(1L, lines.line_number())}, "the file may be truncated");
  return w.finish();
}

}  // namespace

MeshFile parse_stl(std::string_view bytes, const std::string& file) {
  if (bytes.size() >= 84) {
    std::uint32_t count;
    std::memcpy(&count, bytes.data() + 80, 4);
    if (84 + 50 * static_cast<std::uint64_t>(count) == bytes.size()) return parse_binary(bytes, count, file);
  }
  std::size_t start = 0;
  while (start < bytes.size() && (is_space(bytes[start]) || bytes[start] == '\n')) ++start;
  if (ascii_lower(std::string(bytes.substr(start, 5))) == "solid" && bytes.find('\0') == std::string_view::npos) {
    return parse_ascii(bytes, file);
  }
  throw InvalidInput("neither a binary STL (84 + 50 bytes a triangle, " + std::to_string(bytes.size()) +
                     " bytes here) nor an ASCII one (starting 'solid')", {file}, "the file may be truncated or not STL");
}

std::string format_stl(const Mesh& mesh) {
  std::string out(80, ' ');
  out.replace(0, 28, "binary STL written by tstn  ");
  append_little_endian(out, static_cast<std::uint32_t>(mesh.F.rows()));
  out.reserve(out.size() + 50 * static_cast<std::size_t>(mesh.F.rows()));
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    const Eigen::RowVector3d a = mesh.V.row(mesh.F(f, 0)), b = mesh.V.row(mesh.F(f, 1)), c = mesh.V.row(mesh.F(f, 2));
    const Eigen::RowVector3d n = (b - a).cross(c - a).normalized();
    for (const Eigen::RowVector3d& p : {n.allFinite() ? n : Eigen::RowVector3d::Zero().eval(), a, b, c}) {
      for (int k = 0; k < 3; ++k) append_little_endian(out, static_cast<float>(p(k)));
    }
    out.append(2, '\0');  // attribute byte count
  }
  return out;
}

}  // namespace tstn::geometry::internal
