#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include "tstn/evaluation/metrics/compare.h"
#include "tstn/evaluation/metrics/gtest.h"
#include "tstn/geometry/mesh/primitives.h"
#include "test_support.h"

namespace tstn::eval {
namespace {
using test::expect_error;

TEST(Compare, IdenticalInputIsWithinZeroTolerance) {
  const geometry::Mesh m = geometry::make_icosphere(2);
  const Comparison c = compare(m, m);
  EXPECT_EQ(c.hausdorff, 0.0);
  EXPECT_EQ(c.rmsd, 0.0);
  EXPECT_EQ(c.edge_error, 0.0);
  EXPECT_TRUE(exceeded(c, {0.0, 0.0, 0.0}).empty());
  EXPECT_MESH_NEAR(m, m, 0.0);
}

TEST(Compare, ReportsTheWorstFrameAndWhatIsExceeded) {
  const geometry::Mesh m = geometry::make_icosphere(1);
  geometry::MeshSequence a, b;
  a.F = b.F = m.F;
  for (int t = 0; t < 4; ++t) {
    a.frames.push_back(m.V);
    b.frames.push_back(m.V);
  }
  b.frames[2](3, 0) += 0.02;  // one vertex 2 cm off in frame 2
  const Comparison c = compare(a, b);
  EXPECT_EQ(c.hausdorff_frame, 2);
  EXPECT_EQ(c.rmsd_frame, 2);
  EXPECT_GT(c.hausdorff, 0.0);
  EXPECT_LE(c.hausdorff, 0.02 + 1e-12);
  EXPECT_NEAR(c.rmsd, 0.02 / std::sqrt(static_cast<double>(m.num_vertices())), 1e-12);
  EXPECT_GT(c.edge_error, 0.0);
  Tolerances t;
  t.max_rmsd = 1e-4;
  const auto over = exceeded(c, t);
  ASSERT_EQ(over.size(), 1u);
  EXPECT_NE(over[0].find("RMSD"), std::string::npos);
  EXPECT_NE(over[0].find("frame 2"), std::string::npos);
  EXPECT_NE(summary(c).find("4 frames"), std::string::npos);
  EXPECT_SEQUENCE_NEAR(a, b, 0.03);
  EXPECT_NONFATAL_FAILURE(EXPECT_SEQUENCE_NEAR(a, b, 0.001), "frame 2");
}

TEST(Compare, WithoutCorrespondenceOnlyTheHausdorffDistanceIsDefined) {
  const geometry::Mesh coarse = geometry::make_icosphere(1), fine = geometry::make_icosphere(3);
  const Comparison c = compare(coarse, fine);
  EXPECT_FALSE(c.corresponding);
  EXPECT_TRUE(std::isnan(c.rmsd));
  Tolerances hausdorff_only;
  hausdorff_only.max_hausdorff = 0.5;  // vertices of the fine sphere lie up to ~0.3 from the coarse ones
  EXPECT_TRUE(exceeded(c, hausdorff_only).empty());
  Tolerances rmsd;
  rmsd.max_rmsd = 0.1;
  expect_error<InvalidInput>([&] { exceeded(c, rmsd); }, {"same vertex count", "42", "642"});
  EXPECT_NONFATAL_FAILURE(EXPECT_MESH_NEAR(coarse.V, geometry::Vertices(coarse.V * 1.5), 0.01), "Hausdorff");
}

}  // namespace
}  // namespace tstn::eval
