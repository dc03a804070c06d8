#include <gtest/gtest.h>

#include <random>

#include "tstn/evaluation/metrics/per_vertex_error.h"
#include "tstn/evaluation/metrics/rmsd.h"
#include "tstn/geometry/core/error.h"
#include "tstn/geometry/mesh/primitives.h"

namespace tstn::eval {
namespace {

TEST(Rmsd, ZeroOnIdenticalInput) {
  const geometry::Mesh m = geometry::make_icosphere(2);
  EXPECT_EQ(rmsd(m.V, m.V), 0.0);
  EXPECT_EQ(per_vertex_error(m.V, m.V).maxCoeff(), 0.0);
}

TEST(Rmsd, UniformTranslationGivesItsLength) {
  const geometry::Mesh m = geometry::make_icosphere(2);
  geometry::Vertices W = m.V;
  W.rowwise() += Eigen::RowVector3d(0.03, -0.04, 0.0);
  EXPECT_NEAR(rmsd(m.V, W), 0.05, 1e-15);
}

TEST(Rmsd, MatchesTheDefinitionOnRandomData) {
  std::mt19937 rng(3);
  std::normal_distribution<double> g;
  geometry::Vertices A(50, 3), B(50, 3);
  for (Eigen::Index i = 0; i < A.size(); ++i) {
    A.data()[i] = g(rng);
    B.data()[i] = g(rng);
  }
  double sum = 0.0;
  for (Eigen::Index i = 0; i < 50; ++i) sum += (A.row(i) - B.row(i)).squaredNorm();
  EXPECT_NEAR(rmsd(A, B), std::sqrt(sum / 50.0), 1e-12);
  // It is the usual root-mean-square, so it never exceeds the largest vertex error.
  EXPECT_LE(rmsd(A, B), per_vertex_error(A, B).maxCoeff());
}

TEST(Rmsd, SequenceReportsTheWorstFrame) {
  geometry::MeshSequence a, b;
  a.F = b.F = geometry::make_cube().F;
  for (int t = 0; t < 4; ++t) {
    a.push_back(geometry::make_cube().V);
    geometry::Vertices V = geometry::make_cube().V;
    V.col(2).array() += (t == 2 ? 0.5 : 0.1);
    b.push_back(V);
  }
  const FrameSeries r = rmsd(a, b);
  EXPECT_EQ(r.worst_frame, 2);
  EXPECT_NEAR(r.max, 0.5, 1e-15);
  EXPECT_NEAR(r.mean, (0.1 * 3 + 0.5) / 4, 1e-15);
}

TEST(Rmsd, MismatchedInputsAreRefused) {
  EXPECT_THROW(rmsd(geometry::make_cube().V, geometry::make_icosphere(0).V), InvalidInput);
  EXPECT_THROW(rmsd(geometry::Vertices(0, 3), geometry::Vertices(0, 3)), InvalidInput);
  geometry::MeshSequence a, b;
  a.push_back(geometry::make_cube().V);
  EXPECT_THROW(rmsd(a, b), InvalidInput);
  b.push_back(geometry::make_icosphere(0).V);
  try {
    rmsd(a, b);
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_EQ(e.where().frame, 0);
  }
}

}  // namespace
}  // namespace tstn::eval
