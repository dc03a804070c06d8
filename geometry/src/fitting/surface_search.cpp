#include "tstn/geometry/fitting/surface_search.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "tstn/geometry/bodies/internal/cgal_mesh_ops.h"
#include "tstn/geometry/core/parallel_for.h"
#include "tstn/geometry/mesh/closest_point_on_triangle.h"
#include "tstn/geometry/mesh/edges.h"
#include "tstn/geometry/mesh/kd_tree.h"

namespace tstn::geometry {
namespace {

// Per face, the boundary bits of SurfaceSearch::border_: an edge in one face only is a boundary
// edge, and its two ends are boundary vertices.
std::vector<unsigned char> border_bits(const Faces& F, Eigen::Index num_vertices) {
  struct HalfEdge {
    int a, b, face, corner;
  };
  std::vector<HalfEdge> half;
  half.reserve(static_cast<std::size_t>(3 * F.rows()));
  for (int f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, (k + 1) % 3), b = F(f, (k + 2) % 3);
      half.push_back({std::min(a, b), std::max(a, b), f, k});
    }
  }
  std::sort(half.begin(), half.end(), [](const HalfEdge& x, const HalfEdge& y) { return x.a != y.a ? x.a < y.a : x.b < y.b; });
  std::vector<unsigned char> bits(static_cast<std::size_t>(F.rows()), 0);
  std::vector<char> border_vertex(static_cast<std::size_t>(num_vertices), 0);
  for (std::size_t i = 0; i < half.size();) {
    std::size_t j = i;
    while (j < half.size() && half[j].a == half[i].a && half[j].b == half[i].b) ++j;
    if (j - i == 1) {
      bits[static_cast<std::size_t>(half[i].face)] |= static_cast<unsigned char>(1u << half[i].corner);
      border_vertex[static_cast<std::size_t>(half[i].a)] = border_vertex[static_cast<std::size_t>(half[i].b)] = 1;
    }
    i = j;
  }
  for (int f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      if (border_vertex[static_cast<std::size_t>(F(f, k))]) bits[static_cast<std::size_t>(f)] |= static_cast<unsigned char>(8u << k);
    }
  }
  return bits;
}

}  // namespace

SurfaceSearch::SurfaceSearch(const Scan& scan) : points_(scan.points), normals_(scan.normals), faces_(scan.faces) {
  if (faces_.rows() > 0) {
    mesh_ = std::make_unique<internal::GroupedClosestPoints>(Mesh{points_, faces_}, std::vector<int>(static_cast<std::size_t>(faces_.rows()), 0), 1);
    border_ = border_bits(faces_, points_.rows());
  } else {
    cloud_ = std::make_unique<KdTree>(points_);
  }
}

SurfaceSearch::~SurfaceSearch() = default;

double SurfaceSearch::cloud_spacing() const {
  if (!cloud_ || points_.rows() < 2) return 0.0;
  std::vector<double> nearest(static_cast<std::size_t>(points_.rows()));
  parallel_for(points_.rows(), [&](std::ptrdiff_t begin, std::ptrdiff_t end) {
    std::vector<KdTree::Neighbour> two;
    for (std::ptrdiff_t j = begin; j < end; ++j) {
      cloud_->k_nearest(points_.row(j).transpose(), 2, two);
      nearest[static_cast<std::size_t>(j)] = std::sqrt(two.back().squared_distance);
    }
  }, 512);
  std::nth_element(nearest.begin(), nearest.begin() + static_cast<std::ptrdiff_t>(nearest.size() / 2), nearest.end());
  return nearest[nearest.size() / 2];
}

SurfaceHit SurfaceSearch::closest(const Eigen::Vector3d& q) const {
  SurfaceHit hit;
  if (cloud_) {
    const KdTree::Neighbour n = cloud_->nearest(q);
    hit.nearest = n.index;
    hit.point = points_.row(n.index).transpose();
    hit.normal = normals_.row(n.index).transpose();
    hit.squared_distance = n.squared_distance;
    return hit;
  }
  const auto [face, point] = mesh_->closest(0, q);
  const int a = faces_(face, 0), b = faces_(face, 1), c = faces_(face, 2);
  const TrianglePoint tp = closest_point_on_triangle(q, points_.row(a).transpose(), points_.row(b).transpose(),
                                                     points_.row(c).transpose());
  hit.face = face;
  hit.point = tp.point;
  hit.barycentric = tp.barycentric;
  hit.squared_distance = (tp.point - q).squaredNorm();
  const Eigen::Vector3d n = tp.barycentric(0) * normals_.row(a).transpose() + tp.barycentric(1) * normals_.row(b).transpose() +
                            tp.barycentric(2) * normals_.row(c).transpose();
  hit.normal = n.norm() > 1e-12 ? Eigen::Vector3d(n.normalized()) : Eigen::Vector3d::Zero();
  // On an edge (one weight 0) or at a corner (two weights 0): a boundary one makes the hit a rim hit.
  const unsigned char bits = border_[static_cast<std::size_t>(face)];
  int zeros = 0;
  for (int k = 0; k < 3; ++k) zeros += tp.barycentric(k) <= 1e-9;
  for (int k = 0; k < 3; ++k) {
    if (zeros == 1 && tp.barycentric(k) <= 1e-9 && (bits & (1u << k))) hit.on_border = true;
    if (zeros == 2 && tp.barycentric(k) > 1e-9 && (bits & (8u << k))) hit.on_border = true;
  }
  return hit;
}

}  // namespace tstn::geometry
