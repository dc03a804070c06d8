#include "tstn/geometry/mesh/topology_report.h"

#include <algorithm>
#include <vector>

#include "tstn/geometry/mesh/internal/union_find.h"

namespace tstn::geometry {
namespace {

struct HalfEdge {
  int lo;       // smaller endpoint
  int hi;       // larger endpoint
  bool forward; // traversed lo -> hi by its face
  Eigen::Index face;
  bool operator<(const HalfEdge& o) const {
    return lo != o.lo ? lo < o.lo : hi != o.hi ? hi < o.hi : face < o.face;
  }
};

}  // namespace

TopologyReport topology_report(const Faces& F, Eigen::Index num_vertices) {
  TopologyReport r;
  r.vertices = num_vertices;
  r.faces = F.rows();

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
      half.push_back({std::min(u, w), std::max(u, w), u < w, f});
    }
  }
  r.unreferenced_vertices =
      num_vertices - static_cast<Eigen::Index>(std::count(referenced.begin(), referenced.end(), 1));
  std::sort(half.begin(), half.end());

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
    for (std::size_t k = i + 1; k < j; ++k) face_sets.unite(half[i].face, half[k].face);
    if (count == 2) {
      if (half[i].forward == half[i + 1].forward) ++r.misoriented_edges;
      for (int v : {half[i].lo, half[i].hi}) {
        corners.unite(corner_of(half[i].face, v), corner_of(half[i + 1].face, v));
      }
    }
    i = j;
  }

  // Count fans per vertex: the distinct corner sets among its corners.
  std::vector<std::vector<std::size_t>> fans(static_cast<std::size_t>(num_vertices));
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      fans[F(f, k)].push_back(corners.find(static_cast<std::size_t>(f * 3 + k)));
    }
  }
  for (auto& sets : fans) {
    std::sort(sets.begin(), sets.end());
    if (std::unique(sets.begin(), sets.end()) - sets.begin() > 1) ++r.nonmanifold_vertices;
  }

  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    if (face_sets.find(static_cast<std::size_t>(f)) == static_cast<std::size_t>(f)) ++r.components;
  }
  r.euler_characteristic = static_cast<long>(num_vertices - r.unreferenced_vertices) -
                           static_cast<long>(r.edges) + static_cast<long>(r.faces);
  return r;
}

}  // namespace tstn::geometry
