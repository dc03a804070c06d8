// An exact kd-tree over 3D points for nearest-neighbour and radius queries. It serves the exact
// vertex Hausdorff distance (whose early-exit query FLANN and nanoflann do not offer), contact
// detection and the contact-preserving baseline.
#pragma once

#include <limits>
#include <vector>

#include <Eigen/Core>

#include "tstn/geometry/mesh/mesh.h"

namespace tstn::geometry {

class KdTree {
 public:
  struct Neighbour {
    Eigen::Index index = -1;                                       // into the points given
    double squared_distance = std::numeric_limits<double>::infinity();  // metres squared
  };

  // points  #P by 3 (copied; the tree does not keep a reference). Throws tstn::InvalidInput for
  // non-finite coordinates.
  explicit KdTree(const Vertices& points, int leaf_size = 8);

  Eigen::Index size() const { return static_cast<Eigen::Index>(order_.size()); }

  // The nearest point to q. With stop_below_squared > 0 the search may stop at the first point
  // found closer than that (squared) distance and return it: the early exit of the Hausdorff
  // distance. With the default 0 it is exact. An empty tree returns index -1.
  Neighbour nearest(const Eigen::Vector3d& q, double stop_below_squared = 0.0) const;

  // Appends the indices of every point within `radius` (inclusive) of q, in no particular order.
  void within(const Eigen::Vector3d& q, double radius, std::vector<Eigen::Index>& out) const;

  // The k nearest points to q, nearest first (ties in any order); fewer when the tree holds fewer.
  // Exact. `out` is overwritten.
  void k_nearest(const Eigen::Vector3d& q, int k, std::vector<Neighbour>& out) const;

 private:
  struct Node {
    double lo[3], hi[3];  // bounding box of the node's points
    int begin, end;       // range in points_ / order_
    int left, right;      // children, -1 for a leaf
  };
  // An inner node's children, the one whose box is nearer to q first, with the boxes' squared distances.
  struct Near {
    int first, second;
    double first_distance, second_distance;
  };
  Near nearer_child(const Node& node, const double* q) const;
  int build(int begin, int end, int leaf_size);
  void nearest(int node, const double* q, double stop, Neighbour& best) const;
  void within(int node, const double* q, double r2, std::vector<Eigen::Index>& out) const;
  void k_nearest(int node, const double* q, std::size_t k, std::vector<Neighbour>& heap) const;

  std::vector<double> points_;        // packed xyz in tree order
  std::vector<Eigen::Index> order_;   // tree order -> input index
  std::vector<Node> nodes_;
};

}  // namespace tstn::geometry
