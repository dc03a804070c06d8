// Object File Format: an `OFF` header (also COFF, NOFF, STOFF...), then `#V #F #E`, the vertices and
// the faces as `n i_1 ... i_n [colour]`. Comments run from '#' to the end of a line.
#include <string>
#include <vector>

#include "tstn/geometry/core/error.h"
#include "mesh_formats.h"
#include "tstn/geometry/core/internal/text_parse.h"

namespace tstn::geometry::internal {
namespace {

// Yields the tokens of a text one line at a time, with comments removed.
class OffLines {
 public:
  explicit OffLines(std::string_view text) : reader_(text) {}
  // Next line that has tokens; false at the end of the text.
  bool next(std::vector<std::string_view>& tokens) {
    std::string_view line;
    while (reader_.next(line)) {
      const std::size_t hash = line.find('#');
      if (hash != std::string_view::npos) line = line.substr(0, hash);
      split_tokens(line, tokens);
      if (!tokens.empty()) return true;
    }
    return false;
  }
  long line_number() const { return reader_.line_number(); }

 private:
  LineReader reader_;
};

}  // namespace

MeshFile parse_off(std::string_view text, const std::string& file) {
  OffLines lines(text);
  std::vector<std::string_view> tokens;
  auto fail = [&](const std::string& what, const std::string& hint = "") {
    throw InvalidInput(what, {file, lines.line_number()}, hint);
  };
  if (!lines.next(tokens)) fail("the file is empty", "an OFF file starts with 'OFF'");
  const std::string_view magic = tokens[0];
  if (magic.size() < 3 || magic.substr(magic.size() - 3) != "OFF") {
    fail("not an OFF file: the header must end in 'OFF', found '" + std::string(magic) + "'");
  }
  if (magic.find('4') != std::string_view::npos || magic.find('n') != std::string_view::npos) {
    fail("'" + std::string(magic) + "' (4D or n-dimensional OFF) is not supported");
  }

  std::vector<std::string_view> counts(tokens.begin() + 1, tokens.end());
  if (counts.empty()) {
    if (!lines.next(tokens)) fail("the file ends before the vertex and face counts");
    counts = tokens;
  }
  long nv = 0, nf = 0;
  if (counts.size() < 2 || !parse_int(counts[0], nv) || !parse_int(counts[1], nf) || nv < 0 ||
      nf < 0) {
    fail("expected the counts '#vertices #faces #edges'");
  }

  MeshFile out;
  std::vector<double> coords;
  coords.reserve(static_cast<std::size_t>(nv) * 3);
  for (long v = 0; v < nv; ++v) {
    if (!lines.next(tokens)) {
      fail("the file ends after " + std::to_string(v) + " of " + std::to_string(nv) + " vertices",
           "the file is truncated");
    }
    if (tokens.size() < 3) fail("vertex " + std::to_string(v) + " has fewer than 3 coordinates");
    // Colours, normals and texture coordinates after xyz are ignored.
    for (int k = 0; k < 3; ++k) {
      double value;
      if (!parse_double(tokens[k], value)) fail("'" + std::string(tokens[k]) + "' is not a number");
      if (!std::isfinite(value)) {
        fail("vertex " + std::to_string(v) + " has a NaN or infinite coordinate",
             "repair or re-export the mesh");
      }
      coords.push_back(value);
    }
  }
  std::vector<int> tris;
  std::vector<int> corners;
  for (long f = 0; f < nf; ++f) {
    if (!lines.next(tokens)) {
      fail("the file ends after " + std::to_string(f) + " of " + std::to_string(nf) + " faces",
           "the file is truncated");
    }
    long n = 0;
    if (!parse_int(tokens[0], n) || n < 3) {
      fail("face " + std::to_string(f) + " must start with its corner count (3 or more)");
    }
    if (static_cast<long>(tokens.size()) < n + 1) {
      fail("face " + std::to_string(f) + " lists fewer than its " + std::to_string(n) + " corners");
    }
    corners.clear();
    for (long k = 1; k <= n; ++k) {
      long index;
      if (!parse_int(tokens[k], index)) {
        fail("'" + std::string(tokens[k]) + "' is not a vertex index");
      }
      if (index < 0 || index >= nv) {
        fail("face " + std::to_string(f) + " uses vertex " + std::to_string(index) +
                 " but the file has " + std::to_string(nv) + " vertices",
             "face indices must lie in [0, #V)");
      }
      corners.push_back(static_cast<int>(index));
    }
    if (n > 3) ++out.polygons_split;
    triangulate_fan(corners, corners.size(), [&](int a, int b, int c) {
      tris.insert(tris.end(), {a, b, c});
    });
  }
  out.file_vertices = nv;
  out.mesh.V = Eigen::Map<const Vertices>(coords.data(), nv, 3);
  out.mesh.F = Eigen::Map<const Faces>(tris.data(), static_cast<Eigen::Index>(tris.size() / 3), 3);
  return out;
}

std::string format_off(const Mesh& mesh) {
  std::string out = "OFF\n";
  append_int(out, mesh.V.rows());
  out += ' ';
  append_int(out, mesh.F.rows());
  out += " 0\n";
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

}  // namespace tstn::geometry::internal
