#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "tstn/geometry/core/error.h"
#include "tstn/geometry/mesh/kd_tree.h"
#include "test_support.h"

namespace tstn::geometry {
namespace {
using test::expect_error;

Vertices random_points(int n, unsigned seed, double spread = 1.0) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> d(0.0, spread);
  Vertices V(n, 3);
  for (int i = 0; i < n; ++i) V.row(i) << d(rng), d(rng), 0.2 * d(rng);
  return V;
}

TEST(KdTree, NearestAndWithinMatchBruteForce) {
  for (int n : {1, 7, 300, 2000}) {
    SCOPED_TRACE(n);
    const Vertices P = random_points(n, static_cast<unsigned>(n)), Q = random_points(200, 99, 1.2);
    const KdTree tree(P, 4);
    EXPECT_EQ(tree.size(), n);
    for (Eigen::Index i = 0; i < Q.rows(); ++i) {
      const Eigen::Vector3d q = Q.row(i).transpose();
      Eigen::Index best = 0;
      for (Eigen::Index j = 1; j < n; ++j) {
        if ((P.row(j) - Q.row(i)).squaredNorm() < (P.row(best) - Q.row(i)).squaredNorm()) best = j;
      }
      const auto nb = tree.nearest(q);
      EXPECT_DOUBLE_EQ(nb.squared_distance, (P.row(best) - Q.row(i)).squaredNorm());
      // The early exit returns some point closer than the limit whenever one exists.
      const double limit = 1.5 * nb.squared_distance + 1e-3;
      const auto early = tree.nearest(q, limit);
      EXPECT_LT(early.squared_distance, limit);
      EXPECT_DOUBLE_EQ(early.squared_distance, (P.row(early.index) - Q.row(i)).squaredNorm());
      std::vector<Eigen::Index> found;
      tree.within(q, 0.5, found);
      std::sort(found.begin(), found.end());
      std::vector<Eigen::Index> expected;
      for (Eigen::Index j = 0; j < n; ++j) {
        if ((P.row(j) - Q.row(i)).norm() <= 0.5) expected.push_back(j);
      }
      EXPECT_EQ(found, expected);
    }
  }
}

TEST(KdTree, KNearestMatchesASortOfAllDistances) {
  for (int n : {1, 5, 300, 2000}) {
    SCOPED_TRACE(n);
    const Vertices P = random_points(n, static_cast<unsigned>(n) + 7), Q = random_points(50, 5, 1.2);
    const KdTree tree(P, 4);
    std::vector<KdTree::Neighbour> found;
    for (int k : {1, 3, 12}) {
      for (Eigen::Index i = 0; i < Q.rows(); ++i) {
        std::vector<double> all;
        for (Eigen::Index j = 0; j < n; ++j) all.push_back((P.row(j) - Q.row(i)).squaredNorm());
        std::sort(all.begin(), all.end());
        tree.k_nearest(Q.row(i).transpose(), k, found);
        ASSERT_EQ(found.size(), std::min<std::size_t>(static_cast<std::size_t>(k), all.size()));
        for (std::size_t r = 0; r < found.size(); ++r) {
          EXPECT_DOUBLE_EQ(found[r].squared_distance, all[r]);
          EXPECT_DOUBLE_EQ(found[r].squared_distance, (P.row(found[r].index) - Q.row(i)).squaredNorm());
        }
      }
    }
  }
  std::vector<KdTree::Neighbour> none{{3, 1.0}};
  KdTree(Vertices(0, 3)).k_nearest(Eigen::Vector3d::Zero(), 4, none);
  EXPECT_TRUE(none.empty());
}

TEST(KdTree, EmptyAndNonFinite) {
  const KdTree empty{Vertices(0, 3)};
  EXPECT_EQ(empty.nearest(Eigen::Vector3d::Zero()).index, -1);
  Vertices bad = random_points(5, 1);
  bad(2, 1) = std::nan("");
  expect_error<InvalidInput>([&] { KdTree tree(bad); }, {"NaN"});
}

}  // namespace
}  // namespace tstn::geometry
