// Closest points on a scan, built once and queried many times: CGAL's AABB tree over a mesh's
// triangles, the kd-tree over a cloud's points. A hit says whether it lies on the mesh's boundary,
// so that a template vertex facing a hole is not pulled to the hole's rim (Amberg et al. 2007, 3.2).
#pragma once

#include <memory>
#include <vector>

#include "tstn/geometry/fitting/scan.h"

namespace tstn::geometry {

class KdTree;
namespace internal {
class GroupedClosestPoints;
}

struct SurfaceHit {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();   // the closest point, metres
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // the scan's unit normal there (zero: none)
  double squared_distance = 0.0;                      // from the query, square metres
  int face = -1;                                      // meshes: the face the point lies on
  Eigen::Vector3d barycentric = Eigen::Vector3d::Zero();  // meshes: its weights on the face's corners
  Eigen::Index nearest = -1;                          // clouds: the index of the nearest point
  bool on_border = false;                             // meshes: on a boundary edge or boundary vertex
};

class SurfaceSearch {
 public:
  // Keeps what it needs of the scan (a copy): the scan may go away.
  explicit SurfaceSearch(const Scan& scan);
  ~SurfaceSearch();
  SurfaceSearch(const SurfaceSearch&) = delete;
  SurfaceSearch& operator=(const SurfaceSearch&) = delete;

  SurfaceHit closest(const Eigen::Vector3d& q) const;
  bool is_point_cloud() const { return faces_.rows() == 0; }
  // A cloud's spacing: the median distance from a point to its nearest other point (0 for a mesh,
  // and for fewer than two points).
  double cloud_spacing() const;

 private:
  Vertices points_, normals_;
  Faces faces_;
  std::vector<unsigned char> border_;  // meshes: per face, bit k set when the edge opposite corner k is
                                       // a boundary edge; bit 3 + k when corner k is a boundary vertex
  std::unique_ptr<internal::GroupedClosestPoints> mesh_;
  std::unique_ptr<KdTree> cloud_;
};

}  // namespace tstn::geometry
