// CGAL operations behind plain Mesh interfaces, so that CGAL headers stay in few translation units
// (cgal_remesh.cpp, cgal_decimate.cpp).
#pragma once

#include <vector>

#include "tstn/geometry/mesh.h"

namespace tstn::geometry::internal {

// Simplifies a closed manifold mesh by edge collapse (Lindstrom-Turk cost and placement) until at
// most `target_vertices` remain. Deterministic for a given input.
Mesh decimate_edge_collapse(const Mesh& mesh, int target_vertices);

// For each point, the closest point on the surface: its face and barycentric coordinates.
struct SurfacePoints {
  std::vector<int> faces;                                           // #P face indices
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> weights;  // #P by 3, rows sum to 1
};
SurfacePoints closest_surface_points(const Mesh& surface, const Vertices& points);

}  // namespace tstn::geometry::internal
