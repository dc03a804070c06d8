// Wavefront OBJ: `v x y z [...]` and `f a[/t[/n]] b c [d ...]` with 1-based or negative indices;
// `g` statements name groups. Texture coordinates, normals, materials and smoothing are ignored.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "tstn/geometry/core/error.h"
#include "mesh_formats.h"
#include "tstn/geometry/core/internal/text_parse.h"

namespace tstn::geometry::internal {
namespace {

struct Triangle {
  int a, b, c;
  int group;   // index of the `g` statement in force, -1 before the first
  bool splits_polygon;  // first triangle of a face with more than three corners
};

// The statements of one file, then the group selection and the mesh.
class ObjParser {
 public:
  ObjParser(const std::string& file, const MeshReadOptions& options) : file_(file), options_(options) {}

  MeshFile parse(std::string_view text) {
    LineReader reader(text);
    std::string_view line;
    while (reader.next(line)) {
      lineno_ = reader.line_number();
      split_tokens(line, tokens_);
      if (tokens_.empty() || tokens_[0].front() == '#') continue;
      const std::string_view key = tokens_[0];
      if (key == "v") read_vertex();
      else if (key == "f") read_face();
      else if (key == "g") read_group();
      // vt, vn, o, s, usemtl, mtllib, l, p and unknown statements carry nothing tstn uses.
    }
    out_.file_vertices = static_cast<Eigen::Index>(coords_.size() / 3);
    if (!options_.group.empty()) keep_group_only();
    assemble(new_vertex_indices());
    return std::move(out_);  // a member: a plain return would copy the mesh
  }

 private:
  [[noreturn]] void fail(const std::string& what, const std::string& hint = "") const {
    throw InvalidInput(what, {file_, lineno_}, hint);
  }

  void read_vertex() {
    if (tokens_.size() < 4) {
      fail("vertex line has " + std::to_string(tokens_.size() - 1) + " coordinate(s), expected 3",
           "the file may be truncated or garbled");
    }
    for (int k = 1; k <= 3; ++k) {
      double value;
      if (!parse_double(tokens_[static_cast<std::size_t>(k)], value)) {
        fail("'" + printable(tokens_[static_cast<std::size_t>(k)]) + "' is not a number");
      }
      if (!std::isfinite(value)) {
        fail("vertex " + std::to_string(coords_.size() / 3) + " has a NaN or infinite coordinate",
             "repair or re-export the mesh");
      }
      coords_.push_back(value);
    }
  }

  void read_face() {
    if (tokens_.size() < 4) fail("face line has " + std::to_string(tokens_.size() - 1) + " corner(s), expected 3 or more");
    const long nv = static_cast<long>(coords_.size() / 3);
    corners_.clear();
    for (std::size_t k = 1; k < tokens_.size(); ++k) {
      const std::string_view corner = tokens_[k].substr(0, tokens_[k].find('/'));
      long index;
      if (!parse_int(corner, index)) fail("'" + printable(tokens_[k]) + "' is not a face index");
      if (index == 0) fail("face index 0 is invalid: OBJ indices start at 1");
      const long resolved = index > 0 ? index - 1 : nv + index;
      if (resolved < 0 || resolved >= nv) {
        fail("face index " + std::to_string(index) + " is out of range: " + std::to_string(nv) +
                 " vertices are defined before this line",
             "face indices must refer to vertices defined above them");
      }
      corners_.push_back(static_cast<int>(resolved));
    }
    bool first = corners_.size() > 3;
    triangulate_fan(corners_, corners_.size(), [&](int a, int b, int c) {
      triangles_.push_back({a, b, c, current_statement_, first});
      first = false;
    });
  }

  void read_group() {
    std::vector<int> ids;
    for (std::size_t k = 1; k < tokens_.size(); ++k) {
      const std::string name(tokens_[k]);
      auto it = std::find(out_.groups.begin(), out_.groups.end(), name);
      if (it == out_.groups.end()) {
        out_.groups.push_back(name);
        it = out_.groups.end() - 1;
      }
      ids.push_back(static_cast<int>(it - out_.groups.begin()));
    }
    statements_.push_back(std::move(ids));
    current_statement_ = static_cast<int>(statements_.size()) - 1;
  }

  // Group selection keeps the triangles whose `g` statement names the group.
  void keep_group_only() {
    const auto it = std::find(out_.groups.begin(), out_.groups.end(), options_.group);
    if (it == out_.groups.end()) {
      std::string known;
      for (std::size_t i = 0; i < out_.groups.size() && i < 12; ++i) known += (i ? ", " : "") + out_.groups[i];
      if (out_.groups.size() > 12) known += ", ...";
      throw InvalidInput("the file has no group '" + options_.group + "'", {file_},
                         out_.groups.empty() ? "it has no `g` groups at all" : "its groups are: " + known);
    }
    const int wanted = static_cast<int>(it - out_.groups.begin());
    std::vector<char> keep_statement(statements_.size(), 0);
    for (std::size_t s = 0; s < statements_.size(); ++s) {
      keep_statement[s] = std::count(statements_[s].begin(), statements_[s].end(), wanted) > 0;
    }
    triangles_.erase(std::remove_if(triangles_.begin(), triangles_.end(),
                                    [&](const Triangle& t) {
                                      return t.group < 0 || !keep_statement[static_cast<std::size_t>(t.group)];
                                    }),
                     triangles_.end());
  }

  // Each file vertex's index in the mesh, -1 for one dropped as unreferenced by the group.
  std::vector<int> new_vertex_indices() const {
    const Eigen::Index nv = out_.file_vertices;
    std::vector<int> new_index(static_cast<std::size_t>(nv));
    for (Eigen::Index v = 0; v < nv; ++v) new_index[static_cast<std::size_t>(v)] = static_cast<int>(v);
    if (!options_.group.empty() && options_.drop_unreferenced) {
      std::vector<char> used(static_cast<std::size_t>(nv), 0);
      for (const Triangle& t : triangles_) {
        used[static_cast<std::size_t>(t.a)] = used[static_cast<std::size_t>(t.b)] = used[static_cast<std::size_t>(t.c)] = 1;
      }
      int kept = 0;
      for (std::size_t v = 0; v < new_index.size(); ++v) new_index[v] = used[v] ? kept++ : -1;
    }
    return new_index;
  }

  void assemble(const std::vector<int>& new_index) {
    const Eigen::Index kept = std::count_if(new_index.begin(), new_index.end(), [](int i) { return i >= 0; });
    out_.mesh.V.resize(kept, 3);
    for (std::size_t v = 0; v < new_index.size(); ++v) {
      if (new_index[v] < 0) continue;
      out_.mesh.V.row(new_index[v]) << coords_[3 * v], coords_[3 * v + 1], coords_[3 * v + 2];
    }
    std::vector<double>().swap(coords_);  // freed before F is filled
    out_.polygons_split =
        std::count_if(triangles_.begin(), triangles_.end(), [](const Triangle& t) { return t.splits_polygon; });
    out_.mesh.F.resize(static_cast<Eigen::Index>(triangles_.size()), 3);
    out_.face_groups.resize(triangles_.size());
    for (std::size_t f = 0; f < triangles_.size(); ++f) {
      const Triangle& t = triangles_[f];
      out_.face_groups[f] = t.group < 0 || statements_[static_cast<std::size_t>(t.group)].empty()
                                ? -1
                                : statements_[static_cast<std::size_t>(t.group)].front();
      out_.mesh.F.row(static_cast<Eigen::Index>(f)) << new_index[static_cast<std::size_t>(t.a)],
          new_index[static_cast<std::size_t>(t.b)], new_index[static_cast<std::size_t>(t.c)];
    }
  }

  const std::string& file_;
  const MeshReadOptions& options_;
  MeshFile out_;
  std::vector<double> coords_;
  std::vector<Triangle> triangles_;
  std::vector<std::vector<int>> statements_;  // group ids named by each `g` statement
  int current_statement_ = -1;
  long lineno_ = 0;
  std::vector<std::string_view> tokens_;
  std::vector<int> corners_;
};

}  // namespace

MeshFile parse_obj(std::string_view text, const std::string& file, const MeshReadOptions& options) {
  return ObjParser(file, options).parse(text);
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
