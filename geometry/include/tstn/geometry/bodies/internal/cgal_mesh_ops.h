// CGAL operations behind plain Mesh interfaces, so that CGAL's mesh-processing headers stay in one
// translation unit (cgal_mesh_ops.cpp).
#pragma once

#include <memory>
#include <utility>
#include <vector>

#include "tstn/geometry/mesh/mesh.h"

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

// Closest-point queries restricted to one group of a mesh's faces (a body part): one CGAL AABB tree
// per group over a triangle soup (no manifoldness needed), built once.
class GroupedClosestPoints {
 public:
  // face_group  #F group indices in [0, groups), or -1 for a face in no group.
  GroupedClosestPoints(const Mesh& surface, const std::vector<int>& face_group, int groups);
  ~GroupedClosestPoints();
  GroupedClosestPoints(const GroupedClosestPoints&) = delete;
  GroupedClosestPoints& operator=(const GroupedClosestPoints&) = delete;

  bool empty(int group) const;
  // Squared distance from p to the group's bounding box (0 inside it).
  double box_squared_distance(int group, const Eigen::Vector3d& p) const;
  // The group's face closest to p, and the closest point on it. The group must not be empty.
  std::pair<int, Eigen::Vector3d> closest(int group, const Eigen::Vector3d& p) const;

 private:
  struct Trees;
  std::unique_ptr<Trees> trees_;
};

}  // namespace tstn::geometry::internal
