// Object File Format: an `OFF` header (also COFF, NOFF, STOFF...), then `#V #F #E`, the vertices and
// the faces as `n i_1 ... i_n [colour]`. Comments run from '#' to the end of a line.
#include <algorithm>
#include <cmath>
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

// The header and counts, then the vertices, then the faces.
class OffParser {
 public:
  OffParser(std::string_view text, const std::string& file) : lines_(text), file_(file), bytes_(text.size()) {}

  MeshFile parse() {
    read_counts();
    read_vertices();
    read_faces();
    out_.file_vertices = nv_;
    out_.mesh.V = Eigen::Map<const Vertices>(coords_.data(), nv_, 3);
    std::vector<double>().swap(coords_);  // freed before F is filled, and the result moved out
    out_.mesh.F = Eigen::Map<const Faces>(tris_.data(), static_cast<Eigen::Index>(tris_.size() / 3), 3);
    std::vector<int>().swap(tris_);
    return std::move(out_);
  }

 private:
  [[noreturn]] void fail(const std::string& what, const std::string& hint = "") const {
    throw InvalidInput(what, {file_, std::max(1L, lines_.line_number())}, hint);  // an empty file: line 1
  }

  void read_counts() {
    if (!lines_.next(tokens_)) fail("the file is empty", "an OFF file starts with 'OFF'");
    const std::string_view magic = tokens_[0];
    if (magic.size() < 3 || magic.substr(magic.size() - 3) != "OFF") {
      fail("not an OFF file: the header must end in 'OFF', found '" + printable(magic) + "'");
    }
    if (magic.find('4') != std::string_view::npos || magic.find('n') != std::string_view::npos) {
      fail("'" + printable(magic) + "' (4D or n-dimensional OFF) is not supported");
    }
    std::vector<std::string_view> counts(tokens_.begin() + 1, tokens_.end());
    if (counts.empty()) {
      if (!lines_.next(tokens_)) fail("the file ends before the vertex and face counts");
      counts = tokens_;
    }
    if (counts.size() < 2 || !parse_int(counts[0], nv_) || !parse_int(counts[1], nf_) || nv_ < 0 || nf_ < 0) {
      fail("expected the counts '#vertices #faces #edges'");
    }
    // A vertex line takes at least 6 bytes ("0 0 0\n") and a face line 8: counts beyond what the
    // file can hold are refused before anything is allocated for them.
    const long most = static_cast<long>(bytes_ / 6) + 1;
    if (nv_ > most || nf_ > most) {
      fail("the header declares " + std::to_string(nv_) + " vertices and " + std::to_string(nf_) +
               " faces, more than the file's " + std::to_string(bytes_) + " bytes can hold",
           "the file is truncated or its counts are wrong");
    }
  }

  void read_vertices() {
    coords_.reserve(static_cast<std::size_t>(nv_) * 3);
    for (long v = 0; v < nv_; ++v) {
      if (!lines_.next(tokens_)) {
        fail("the file ends after " + std::to_string(v) + " of " + std::to_string(nv_) + " vertices",
             "the file is truncated");
      }
      if (tokens_.size() < 3) fail("vertex " + std::to_string(v) + " has fewer than 3 coordinates");
      // Colours, normals and texture coordinates after xyz are ignored.
      for (std::size_t k = 0; k < 3; ++k) {
        double value;
        if (!parse_double(tokens_[k], value)) fail("'" + printable(tokens_[k]) + "' is not a number");
        if (!std::isfinite(value)) {
          fail("vertex " + std::to_string(v) + " has a NaN or infinite coordinate", "repair or re-export the mesh");
        }
        coords_.push_back(value);
      }
    }
  }

  void read_faces() {
    std::vector<int> corners;
    tris_.reserve(static_cast<std::size_t>(nf_) * 3);  // nf_ is bounded by the file's size above
    for (long f = 0; f < nf_; ++f) {
      if (!lines_.next(tokens_)) {
        fail("the file ends after " + std::to_string(f) + " of " + std::to_string(nf_) + " faces",
             "the file is truncated");
      }
      long n = 0;
      if (!parse_int(tokens_[0], n) || n < 3) {
        fail("face " + std::to_string(f) + " must start with its corner count (3 or more)");
      }
      if (static_cast<long>(tokens_.size()) < n + 1) {
        fail("face " + std::to_string(f) + " lists fewer than its " + std::to_string(n) + " corners");
      }
      corners.clear();
      for (long k = 1; k <= n; ++k) {
        long index;
        const std::string_view token = tokens_[static_cast<std::size_t>(k)];
        if (!parse_int(token, index)) fail("'" + printable(token) + "' is not a vertex index");
        if (index < 0 || index >= nv_) {
          fail("face " + std::to_string(f) + " uses vertex " + std::to_string(index) + " but the file has " +
                   std::to_string(nv_) + " vertices",
               "face indices must lie in [0, #V)");
        }
        corners.push_back(static_cast<int>(index));
      }
      if (n > 3) ++out_.polygons_split;
      triangulate_fan(corners, corners.size(), [&](int a, int b, int c) { tris_.insert(tris_.end(), {a, b, c}); });
    }
  }

  OffLines lines_;
  const std::string& file_;
  std::size_t bytes_;
  std::vector<std::string_view> tokens_;
  long nv_ = 0, nf_ = 0;
  MeshFile out_;
  std::vector<double> coords_;
  std::vector<int> tris_;
};

}  // namespace

MeshFile parse_off(std::string_view text, const std::string& file) { return OffParser(text, file).parse(); }

std::string format_off(const Mesh& mesh) {
  std::string out;
  // The most the text can take, so that it never grows by copying; pages never written stay unused.
  out.reserve(64 + static_cast<std::size_t>(mesh.V.rows()) * 3 * 26 + static_cast<std::size_t>(mesh.F.rows()) * 36);
  out = "OFF\n";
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
