#include <gtest/gtest.h>

#include <random>

#include "tstn/evaluation/metrics/hausdorff.h"
#include "tstn/evaluation/metrics/surface_hausdorff.h"
#include "tstn/geometry/core/error.h"
#include "tstn/geometry/mesh/closest_point_on_triangle.h"
#include "tstn/geometry/mesh/primitives.h"
#include "test_support.h"

namespace tstn::eval {
namespace {
using test::expect_error;

geometry::Vertices random_points(int n, unsigned seed, double spread = 1.0) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> d(0.0, spread);
  geometry::Vertices V(n, 3);
  for (int i = 0; i < n; ++i) V.row(i) << d(rng), d(rng), d(rng);
  return V;
}

TEST(VertexHausdorff, KdTreeEqualsBruteForceOnRandomSets) {
  for (const auto& [na, nb] : std::vector<std::pair<int, int>>{{1, 1}, {1, 50}, {200, 200}, {500, 120}, {1500, 1500}}) {
    SCOPED_TRACE(std::to_string(na) + " x " + std::to_string(nb));
    const geometry::Vertices A = random_points(na, static_cast<unsigned>(na)), B = random_points(nb, 77, 1.3);
    // Equal sizes also exercise the paired bound, on sets that are and are not perturbations.
    const geometry::Vertices C = A + 0.01 * random_points(na, 5);
    for (const auto& [P, Q] : {std::pair{A, B}, std::pair{A, C}}) {
      const HausdorffResult fast = vertex_hausdorff(P, Q), slow = vertex_hausdorff_brute_force(P, Q);
      EXPECT_DOUBLE_EQ(fast.a_to_b, slow.a_to_b);
      EXPECT_DOUBLE_EQ(fast.b_to_a, slow.b_to_a);
      EXPECT_DOUBLE_EQ(fast.value, std::max(slow.a_to_b, slow.b_to_a));
      // `where` names a point that attains the directed distance.
      double best = 1e300;
      for (Eigen::Index j = 0; j < Q.rows(); ++j) best = std::min(best, (P.row(fast.where_a) - Q.row(j)).norm());
      EXPECT_DOUBLE_EQ(best, fast.a_to_b);
    }
  }
}

TEST(VertexHausdorff, ZeroOnIdenticalSetsAndInvariantToPermutation) {
  const geometry::Vertices A = random_points(300, 3), B = random_points(280, 4);
  EXPECT_EQ(vertex_hausdorff(A, A).value, 0.0);
  std::vector<int> perm(300);
  std::iota(perm.begin(), perm.end(), 0);
  std::shuffle(perm.begin(), perm.end(), std::mt19937(9));
  geometry::Vertices P(300, 3);
  for (int i = 0; i < 300; ++i) P.row(i) = A.row(perm[static_cast<std::size_t>(i)]);
  EXPECT_EQ(vertex_hausdorff(P, A).value, 0.0);
  EXPECT_DOUBLE_EQ(vertex_hausdorff(P, B).value, vertex_hausdorff(A, B).value);
  EXPECT_DOUBLE_EQ(vertex_hausdorff(B, A).value, vertex_hausdorff(A, B).value);  // symmetric
}

TEST(VertexHausdorff, SequencesAndBadInput) {
  geometry::MeshSequence a, b;
  a.frames = {random_points(50, 1), random_points(50, 2)};
  b.frames = {a.frames[0], a.frames[1] + geometry::Vertices::Constant(50, 3, 0.0)};
  b.frames[1](7, 1) += 0.25;
  const FrameSeries s = vertex_hausdorff(a, b);
  EXPECT_EQ(s.per_frame(0), 0.0);
  EXPECT_EQ(s.worst_frame, 1);
  EXPECT_LE(s.max, 0.25);
  EXPECT_GT(s.max, 0.0);
  expect_error<InvalidInput>([&] { vertex_hausdorff(geometry::Vertices(0, 3), a.frames[0]); }, {"empty"});
  b.frames.pop_back();
  expect_error<InvalidInput>([&] { vertex_hausdorff(a, b); }, {"2 and 1 frames"});
}

// Distance from p to the nearest point of a mesh's surface, by brute force over its triangles.
double point_to_surface(const Eigen::Vector3d& p, const geometry::Mesh& m) {
  double best = 1e300;
  for (Eigen::Index f = 0; f < m.num_faces(); ++f) {
    const auto c = geometry::closest_point_on_triangle(p, m.V.row(m.F(f, 0)).transpose(), m.V.row(m.F(f, 1)).transpose(),
                                                       m.V.row(m.F(f, 2)).transpose());
    best = std::min(best, (c.point - p).norm());
  }
  return best;
}

// A lower bound of the one-sided surface distance from dense samples of A (barycentric grids on
// every triangle); the true value exceeds it by at most the sample spacing.
double dense_directed(const geometry::Mesh& A, const geometry::Mesh& B, int steps) {
  double worst = 0.0;
  for (Eigen::Index f = 0; f < A.num_faces(); ++f) {
    const Eigen::Vector3d a = A.V.row(A.F(f, 0)).transpose(), b = A.V.row(A.F(f, 1)).transpose(),
                          c = A.V.row(A.F(f, 2)).transpose();
    for (int i = 0; i <= steps; ++i) {
      for (int j = 0; i + j <= steps; ++j) {
        const double u = static_cast<double>(i) / steps, v = static_cast<double>(j) / steps;
        worst = std::max(worst, point_to_surface(a + u * (b - a) + v * (c - a), B));
      }
    }
  }
  return worst;
}

TEST(SurfaceHausdorff, LiesWithinItsBoundOfADenseSamplingEstimate) {
  const geometry::Mesh A = geometry::make_icosphere(1, 1.0);
  geometry::Mesh B = geometry::make_icosphere(2, 1.0);
  B.V.col(1) *= 1.2;  // an ellipsoid: the surfaces differ most at the poles
  B.V.row(5) *= 1.1;
  const SurfaceHausdorffResult r = surface_hausdorff(A, B, {1e-4});
  EXPECT_EQ(r.bound, 1e-4);
  const int steps = 12;
  const double dense = std::max(dense_directed(A, B, steps), dense_directed(B, A, steps));
  // The dense estimate is a lower bound within about one sample spacing (edges under 1.3 m / 12).
  EXPECT_GE(r.value + r.bound, dense);
  EXPECT_LE(r.value - r.bound, dense + 1.3 / steps * 0.05);
  EXPECT_NEAR(surface_hausdorff(A, A, {1e-4}).value, 0.0, 1e-4);
  // A surface is closer than its vertices: the vertex distance is an upper bound here.
  EXPECT_LE(r.value - r.bound, vertex_hausdorff(A.V, B.V).value);
}

TEST(SurfaceHausdorff, RefusesBadInput) {
  const geometry::Mesh A = geometry::make_icosphere(1);
  expect_error<InvalidInput>([&] { surface_hausdorff(A, geometry::Mesh{}, {1e-3}); }, {"mesh B", "empty"});
  expect_error<InvalidInput>([&] { surface_hausdorff(A, A, {0.0}); }, {"bound", "positive"});
  geometry::Mesh bad = A;
  bad.F(0, 0) = 100000;
  expect_error<InvalidInput>([&] { surface_hausdorff(bad, A, {1e-3}); }, {"mesh A", "face index"});
}

}  // namespace
}  // namespace tstn::eval
