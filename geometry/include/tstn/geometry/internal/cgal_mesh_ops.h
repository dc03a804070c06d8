// CGAL operations behind plain Mesh interfaces, so that CGAL's mesh-processing headers stay in one
// translation unit (cgal_mesh_ops.cpp).
#pragma once

#include <vector>

#include "tstn/geometry/mesh.h"

namespace tstn::geometry::internal {

// Remeshes a closed manifold triangle mesh towards edges of `target_edge_length` (metres) with
// CGAL::Polygon_mesh_processing::isotropic_remeshing, projecting onto the input surface. The
// result is compacted and deterministic for a given input. Throws tstn::InvalidInput when the input
// is not a valid polygon mesh.
Mesh isotropic_remesh(const Mesh& mesh, double target_edge_length, int iterations);

// Simplifies a closed manifold mesh by edge collapse (Lindstrom-Turk cost and placement) until at
// most `target_vertices` remain. Deterministic for a given input.
Mesh decimate_edge_collapse(const Mesh& mesh, int target_vertices);

// For each point, the closest point on the surface: its face and barycentric coordinates.
struct SurfacePoints {
  std::vector<int> faces;                                           // #P face indices
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> weights;  // #P by 3, rows sum to 1
};
SurfacePoints closest_surface_points(const Mesh& surface, const Vertices& points);

// For each point, the triangles whose bounding boxes meet the axis-aligned cube of half-side
// `radius` around it, by a CGAL AABB tree over a triangle soup (no manifoldness needed).
std::vector<std::vector<int>> faces_near(const Mesh& surface, const Vertices& points, double radius);

}  // namespace tstn::geometry::internal
