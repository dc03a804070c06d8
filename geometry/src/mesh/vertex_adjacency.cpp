#include "tstn/geometry/mesh/vertex_adjacency.h"

#include "tstn/geometry/mesh/edges.h"

namespace tstn::geometry {

std::vector<std::vector<int>> vertex_adjacency(const Faces& F, Eigen::Index num_vertices) {
  std::vector<std::vector<int>> adjacency(static_cast<std::size_t>(num_vertices));
  // The edge list is sorted by (first, second), so each list comes out sorted after one pass for
  // the larger endpoints and one for the smaller ones.
  const Edges E = edges(F);
  for (Eigen::Index e = 0; e < E.rows(); ++e) adjacency[E(e, 1)].push_back(E(e, 0));
  for (Eigen::Index e = 0; e < E.rows(); ++e) adjacency[E(e, 0)].push_back(E(e, 1));
  return adjacency;
}

}  // namespace tstn::geometry
