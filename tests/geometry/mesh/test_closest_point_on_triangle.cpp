// closest_point_on_triangle against an oracle of its own: the nearest of the plane's projection (when
// it falls inside) and the three edges' closest points, each by its textbook formula. Random
// triangles, thin and degenerate ones included, and points on every side of them.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <random>

#include "tstn/geometry/mesh/closest_point_on_triangle.h"

namespace tstn::geometry {
namespace {

using Eigen::Vector3d;

Vector3d closest_on_segment(const Vector3d& p, const Vector3d& a, const Vector3d& b) {
  const Vector3d d = b - a;
  const double l2 = d.squaredNorm();
  if (l2 == 0.0) return a;
  return a + std::clamp((p - a).dot(d) / l2, 0.0, 1.0) * d;
}

// The distance from p to the triangle: inside its plane's projection, or on an edge.
double oracle_distance(const Vector3d& p, const Vector3d& a, const Vector3d& b, const Vector3d& c) {
  double best = std::min({(p - closest_on_segment(p, a, b)).norm(), (p - closest_on_segment(p, b, c)).norm(),
                          (p - closest_on_segment(p, c, a)).norm()});
  const Vector3d n = (b - a).cross(c - a);
  if (n.squaredNorm() > 1e-24) {
    const Vector3d q = p - (p - a).dot(n) / n.squaredNorm() * n;
    // Inside when q lies on the inner side of all three edges.
    const bool inside = (b - a).cross(q - a).dot(n) >= 0 && (c - b).cross(q - b).dot(n) >= 0 &&
                        (a - c).cross(q - c).dot(n) >= 0;
    if (inside) best = std::min(best, (p - q).norm());
  }
  return best;
}

void expect_on_triangle_and_nearest(const Vector3d& p, const Vector3d& a, const Vector3d& b, const Vector3d& c) {
  const TrianglePoint r = closest_point_on_triangle(p, a, b, c);
  EXPECT_GE(r.barycentric.minCoeff(), -1e-12);
  EXPECT_NEAR(r.barycentric.sum(), 1.0, 1e-12);
  const Vector3d blended = r.barycentric(0) * a + r.barycentric(1) * b + r.barycentric(2) * c;
  EXPECT_LT((blended - r.point).norm(), 1e-9);
  EXPECT_NEAR((p - r.point).norm(), oracle_distance(p, a, b, c), 1e-9);
}

TEST(ClosestPointOnTriangle, MatchesTheOracleOnRandomTriangles) {
  std::mt19937 rng(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  const auto random_point = [&] { return Vector3d(normal(rng), normal(rng), normal(rng)); };
  for (int k = 0; k < 2000; ++k) {
    const Vector3d a = random_point(), b = random_point();
    // Every fourth triangle thin: c near the line through a and b.
    const Vector3d c = k % 4 == 0 ? Vector3d(a + 0.7 * (b - a) + 1e-4 * random_point()) : random_point();
    // Points far off and near, on every side: the plane's regions, the edges' and the corners'.
    const Vector3d p = k % 2 == 0 ? Vector3d(3.0 * random_point()) : Vector3d((a + b + c) / 3.0 + 0.2 * random_point());
    SCOPED_TRACE(k);
    expect_on_triangle_and_nearest(p, a, b, c);
  }
}

TEST(ClosestPointOnTriangle, HandCases) {
  const Vector3d a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  // Above the inside: the foot of the perpendicular.
  TrianglePoint r = closest_point_on_triangle(Vector3d(0.25, 0.25, 2.0), a, b, c);
  EXPECT_LT((r.point - Vector3d(0.25, 0.25, 0)).norm(), 1e-15);
  EXPECT_LT((r.barycentric - Vector3d(0.5, 0.25, 0.25)).norm(), 1e-15);
  // Beyond a corner and beyond an edge.
  r = closest_point_on_triangle(Vector3d(2.0, -1.0, 0.5), a, b, c);
  EXPECT_LT((r.point - b).norm(), 1e-15);
  EXPECT_LT((r.barycentric - Vector3d(0, 1, 0)).norm(), 1e-15);
  r = closest_point_on_triangle(Vector3d(1.0, 1.0, 0.0), a, b, c);
  EXPECT_LT((r.point - Vector3d(0.5, 0.5, 0)).norm(), 1e-15);
  EXPECT_NEAR(r.barycentric(0), 0.0, 1e-15);
}

TEST(ClosestPointOnTriangle, DegenerateTrianglesGiveTheirSegmentOrCorner) {
  const Vector3d a(0, 0, 0), b(2, 0, 0), m(1, 0, 0);
  // Collinear corners: the segment from a to b.
  for (const Vector3d& p : {Vector3d(0.5, 1.0, 0.0), Vector3d(3.0, 1.0, -1.0), Vector3d(-1.0, 0.0, 0.0)}) {
    const TrianglePoint r = closest_point_on_triangle(p, a, b, m);
    EXPECT_NEAR((p - r.point).norm(), (p - closest_on_segment(p, a, b)).norm(), 1e-12);
    EXPECT_GE(r.barycentric.minCoeff(), -1e-12);
    EXPECT_NEAR(r.barycentric.sum(), 1.0, 1e-12);
  }
  // All three corners at one point.
  const TrianglePoint r = closest_point_on_triangle(Vector3d(1, 2, 3), m, m, m);
  EXPECT_LT((r.point - m).norm(), 1e-15);
  EXPECT_NEAR(r.barycentric.sum(), 1.0, 1e-12);
}

}  // namespace
}  // namespace tstn::geometry
