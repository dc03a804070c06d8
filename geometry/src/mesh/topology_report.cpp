#include "tstn/geometry/mesh/topology_report.h"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <numeric>
#include <string>
#include <vector>

#include "tstn/geometry/core/error.h"

#include "tstn/geometry/mesh/internal/union_find.h"

namespace tstn::geometry {
namespace {

// 12 bytes, so that a mesh's 3 x #F half-edges stay within a few times the faces' own size.
struct HalfEdge {
  int lo;                   // smaller endpoint
  int hi;                   // larger endpoint
  std::uint32_t face_dir;   // face x 2, plus 1 when the face traverses lo -> hi
  std::uint32_t face() const { return face_dir >> 1; }
  bool forward() const { return (face_dir & 1u) != 0; }
  bool operator<(const HalfEdge& o) const {
    return lo != o.lo ? lo < o.lo : hi != o.hi ? hi < o.hi : face_dir < o.face_dir;
  }
};

// The half-edges of F (sorted, so that an edge's faces lie together), counting degenerate faces
// and unreferenced vertices into r.
std::vector<HalfEdge> sorted_half_edges(const Faces& F, Eigen::Index num_vertices, TopologyReport& r) {
  std::vector<char> referenced(static_cast<std::size_t>(num_vertices), 0);
  std::vector<HalfEdge> half;
  half.reserve(static_cast<std::size_t>(F.rows()) * 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const int a = F(f, 0), b = F(f, 1), c = F(f, 2);
    if (a == b || b == c || a == c) ++r.degenerate_faces;
    for (int k = 0; k < 3; ++k) {
      const int u = F(f, k);
      const int w = F(f, (k + 1) % 3);
      referenced[u] = 1;
      if (u == w) continue;
      half.push_back({std::min(u, w), std::max(u, w), static_cast<std::uint32_t>(f) * 2u + (u < w ? 1u : 0u)});
    }
  }
  r.unreferenced_vertices =
      num_vertices - static_cast<Eigen::Index>(std::count(referenced.begin(), referenced.end(), 1));
  std::sort(half.begin(), half.end());
  return half;
}

// The vertices with more than one fan: the distinct corner sets among each vertex's corners,
// gathered vertex by vertex into one flat array (offsets by vertex) rather than a vector per vertex.
Eigen::Index count_nonmanifold_vertices(const Faces& F, Eigen::Index num_vertices, internal::UnionFind& corners) {
  std::vector<std::uint32_t> offset(static_cast<std::size_t>(num_vertices) + 1, 0);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) ++offset[static_cast<std::size_t>(F(f, k)) + 1];
  }
  std::partial_sum(offset.begin(), offset.end(), offset.begin());
  std::vector<std::uint32_t> sets(offset.back()), fill(offset.begin(), offset.end() - 1);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      sets[fill[static_cast<std::size_t>(F(f, k))]++] = static_cast<std::uint32_t>(corners.find(static_cast<std::size_t>(f * 3 + k)));
    }
  }
  std::vector<std::uint32_t>().swap(fill);
  Eigen::Index count = 0;
  for (std::size_t v = 0; v + 1 < offset.size(); ++v) {
    const auto first = sets.begin() + offset[v], last = sets.begin() + offset[v + 1];
    std::sort(first, last);
    if (std::unique(first, last) - first > 1) ++count;
  }
  return count;
}

}  // namespace

TopologyReport topology_report(const Faces& F, Eigen::Index num_vertices) {
  TopologyReport r;
  r.vertices = num_vertices;
  r.faces = F.rows();
  // Corner and face indices are 32-bit below (half-edges, disjoint sets): 3 x #F must fit.
  if (F.rows() > static_cast<Eigen::Index>(std::numeric_limits<std::uint32_t>::max() / 3)) {
    throw InvalidInput("the mesh has " + std::to_string(F.rows()) + " faces, more than the topology report handles (" +
                       std::to_string(std::numeric_limits<std::uint32_t>::max() / 3) + ")");
  }

  std::vector<HalfEdge> half = sorted_half_edges(F, num_vertices, r);

  // Corners (f, k) are united across every two-face edge at both shared endpoints: afterwards the
  // corners of a vertex form one set per fan, and a manifold vertex has exactly one fan.
  auto corner_of = [&F](Eigen::Index f, int v) {
    for (int k = 0; k < 3; ++k) {
      if (F(f, k) == v) return static_cast<std::size_t>(f * 3 + k);
    }
    return static_cast<std::size_t>(f * 3);
  };
  internal::UnionFind corners(static_cast<std::size_t>(F.rows()) * 3);
  internal::UnionFind face_sets(static_cast<std::size_t>(F.rows()));

  for (std::size_t i = 0; i < half.size();) {
    std::size_t j = i;
    while (j < half.size() && half[j].lo == half[i].lo && half[j].hi == half[i].hi) ++j;
    const std::size_t count = j - i;
    ++r.edges;
    if (count == 1) ++r.boundary_edges;
    if (count >= 3) ++r.nonmanifold_edges;
    for (std::size_t k = i + 1; k < j; ++k) face_sets.unite(half[i].face(), half[k].face());
    if (count == 2) {
      if (half[i].forward() == half[i + 1].forward()) ++r.misoriented_edges;
      for (int v : {half[i].lo, half[i].hi}) {
        corners.unite(corner_of(half[i].face(), v), corner_of(half[i + 1].face(), v));
      }
    }
    i = j;
  }
  std::vector<HalfEdge>().swap(half);  // freed before the fans are gathered

  r.nonmanifold_vertices = count_nonmanifold_vertices(F, num_vertices, corners);

  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    if (face_sets.find(static_cast<std::size_t>(f)) == static_cast<std::size_t>(f)) ++r.components;
  }
  r.euler_characteristic = static_cast<long>(num_vertices - r.unreferenced_vertices) -
                           static_cast<long>(r.edges) + static_cast<long>(r.faces);
  return r;
}

}  // namespace tstn::geometry
