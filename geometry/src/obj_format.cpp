// Wavefront OBJ: `v x y z [...]` and `f a[/t[/n]] b c [d ...]` with 1-based or negative indices;
// `g` statements name groups. Texture coordinates, normals, materials and smoothing are ignored.
#include <algorithm>
#include <string>
#include <vector>

#include "tstn/error.h"
#include "tstn/geometry/internal/mesh_formats.h"
#include "tstn/geometry/internal/text_parse.h"

namespace tstn::geometry::internal {
namespace {

struct Triangle {
  int a, b, c;
  int group;   // index of the `g` statement in force, -1 before the first
  bool splits_polygon;  // first triangle of a face with more than three corners
};

}  // namespace

MeshFile parse_obj(std::string_view text, const std::string& file,
                   const MeshReadOptions& options) {
  MeshFile out;
  std::vector<double> coords;
  std::vector<Triangle> triangles;
  std::vector<std::vector<int>> statements;  // group ids named by each `g` statement
  int current_statement = -1;

  LineReader reader(text);
  std::string_view line;
  std::vector<std::string_view> tokens;
  std::vector<int> corners;
  while (reader.next(line)) {
    const long lineno = reader.line_number();
    auto fail = [&](const std::string& what, const std::string& hint = "") {
      throw InvalidInput(what, {file, lineno}, hint);
    };
    split_tokens(line, tokens);
    if (tokens.empty() || tokens[0].front() == '#') continue;
    const std::string_view key = tokens[0];
    if (key == "v") {
      if (tokens.size() < 4) {
        fail("vertex line has " + std::to_string(tokens.size() - 1) +
                 " coordinate(s), expected 3", "the file may be truncated or garbled");
      }
      for (int k = 1; k <= 3; ++k) {
        double value;
        if (!parse_double(tokens[k], value)) {
          fail("'" + std::string(tokens[k]) + "' is not a number");
        }
        if (!std::isfinite(value)) {
          fail("vertex " + std::to_string(coords.size() / 3) + " has a NaN or infinite coordinate",
               "repair or re-export the mesh");
        }
        coords.push_back(value);
      }
    } else if (key == "f") {
      if (tokens.size() < 4) {
        fail("face line has " + std::to_string(tokens.size() - 1) + " corner(s), expected 3 or more");
      }
      const long nv = static_cast<long>(coords.size() / 3);
      corners.clear();
      for (std::size_t k = 1; k < tokens.size(); ++k) {
        const std::string_view corner = tokens[k].substr(0, tokens[k].find('/'));
        long index;
        if (!parse_int(corner, index)) {
          fail("'" + std::string(tokens[k]) + "' is not a face index");
        }
        if (index == 0) fail("face index 0 is invalid: OBJ indices start at 1");
        const long resolved = index > 0 ? index - 1 : nv + index;
        if (resolved < 0 || resolved >= nv) {
          fail("face index " + std::to_string(index) + " is out of range: " + std::to_string(nv) +
                   " vertices are defined before this line",
               "face indices must refer to vertices defined above them");
        }
        corners.push_back(static_cast<int>(resolved));
      }
      bool first = corners.size() > 3;
      triangulate_fan(corners, corners.size(), [&](int a, int b, int c) {
        triangles.push_back({a, b, c, current_statement, first});
        first = false;
      });
    } else if (key == "g") {
      std::vector<int> ids;
      for (std::size_t k = 1; k < tokens.size(); ++k) {
        const std::string name(tokens[k]);
        auto it = std::find(out.groups.begin(), out.groups.end(), name);
        if (it == out.groups.end()) {
          out.groups.push_back(name);
          it = out.groups.end() - 1;
        }
        ids.push_back(static_cast<int>(it - out.groups.begin()));
      }
      statements.push_back(std::move(ids));
      current_statement = static_cast<int>(statements.size()) - 1;
    }
    // vt, vn, o, s, usemtl, mtllib, l, p and unknown statements carry nothing tstn uses.
  }

  const Eigen::Index nv = static_cast<Eigen::Index>(coords.size() / 3);
  out.file_vertices = nv;

  // Group selection keeps the triangles whose `g` statement names the group.
  std::vector<char> keep_statement;
  if (!options.group.empty()) {
    const auto it = std::find(out.groups.begin(), out.groups.end(), options.group);
    if (it == out.groups.end()) {
      std::string known;
      for (std::size_t i = 0; i < out.groups.size() && i < 12; ++i) {
        known += (i ? ", " : "") + out.groups[i];
      }
      if (out.groups.size() > 12) known += ", ...";
      throw InvalidInput("the file has no group '" + options.group + "'", {file},
                         out.groups.empty() ? "it has no `g` groups at all"
                                            : "its groups are: " + known);
    }
    const int wanted = static_cast<int>(it - out.groups.begin());
    keep_statement.resize(statements.size(), 0);
    for (std::size_t s = 0; s < statements.size(); ++s) {
      keep_statement[s] = std::count(statements[s].begin(), statements[s].end(), wanted) > 0;
    }
    triangles.erase(std::remove_if(triangles.begin(), triangles.end(),
                                   [&](const Triangle& t) {
                                     return t.group < 0 || !keep_statement[t.group];
                                   }),
                    triangles.end());
  }

  std::vector<int> new_index(static_cast<std::size_t>(nv));
  for (Eigen::Index v = 0; v < nv; ++v) new_index[v] = static_cast<int>(v);
  Eigen::Index kept = nv;
  if (!options.group.empty() && options.drop_unreferenced) {
    std::vector<char> used(static_cast<std::size_t>(nv), 0);
    for (const Triangle& t : triangles) used[t.a] = used[t.b] = used[t.c] = 1;
    kept = 0;
    for (Eigen::Index v = 0; v < nv; ++v) new_index[v] = used[v] ? static_cast<int>(kept++) : -1;
  }

  out.mesh.V.resize(kept, 3);
  for (Eigen::Index v = 0; v < nv; ++v) {
    if (new_index[v] < 0) continue;
    out.mesh.V.row(new_index[v]) << coords[3 * v], coords[3 * v + 1], coords[3 * v + 2];
  }
  out.polygons_split = std::count_if(triangles.begin(), triangles.end(),
                                     [](const Triangle& t) { return t.splits_polygon; });
  out.mesh.F.resize(static_cast<Eigen::Index>(triangles.size()), 3);
  out.face_groups.resize(triangles.size());
  for (std::size_t f = 0; f < triangles.size(); ++f) {
    const Triangle& t = triangles[f];
    out.face_groups[f] = t.group < 0 || statements[static_cast<std::size_t>(t.group)].empty()
                             ? -1
                             : statements[static_cast<std::size_t>(t.group)].front();
    out.mesh.F.row(static_cast<Eigen::Index>(f)) << new_index[t.a], new_index[t.b], new_index[t.c];
  }
  return out;
}

std::string format_obj(const Mesh& mesh) {
  std::string out;
  out.reserve(static_cast<std::size_t>(mesh.V.rows()) * 40 + static_cast<std::size_t>(mesh.F.rows()) * 24);
  out += "# written by tstn\n";
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) {
    out += 'v';
    for (int k = 0; k < 3; ++k) {
      out += ' ';
      append_double(out, mesh.V(v, k));
    }
    out += '\n';
  }
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    out += 'f';
    for (int k = 0; k < 3; ++k) {
      out += ' ';
      append_int(out, mesh.F(f, k) + 1L);
    }
    out += '\n';
  }
  return out;
}

}  // namespace tstn::geometry::internal
