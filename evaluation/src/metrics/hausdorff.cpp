#include "tstn/evaluation/metrics/hausdorff.h"

#include <cmath>
#include <functional>
#include <future>
#include <limits>
#include <numeric>
#include <string>
#include <thread>

#include "tstn/geometry/core/error.h"
#include "tstn/geometry/core/random.h"
#include "tstn/geometry/mesh/kd_tree.h"

namespace tstn::eval {
namespace {

void check(const geometry::Vertices& V, const char* name) {
  if (V.rows() == 0) throw InvalidInput(std::string("the Hausdorff distance needs points, set ") + name + " is empty");
  if (!V.allFinite()) throw InvalidInput(std::string("set ") + name + " has NaN or infinite coordinates");
}

struct Directed {
  double squared = 0.0;
  Eigen::Index where = -1;
};

// max_a min_b ||a - b||^2 with B in a kd-tree. Points are visited in a fixed pseudo-random order so
// that the running maximum grows early; a point whose search finds anything within the running
// maximum cannot raise it and stops there.
Directed directed(const geometry::Vertices& A, const geometry::Vertices& B, const geometry::KdTree& tree,
                  const std::vector<Eigen::Index>& order) {
  const bool paired = A.rows() == B.rows();
  Directed r;
  for (const Eigen::Index i : order) {
    const Eigen::Vector3d a = A.row(i).transpose();
    if (paired && (B.row(i).transpose() - a).squaredNorm() <= r.squared) continue;
    const auto nb = tree.nearest(a, r.squared);
    if (nb.squared_distance > r.squared || r.where < 0) {
      r.squared = nb.squared_distance;
      r.where = i;
    }
  }
  if (r.where < 0) r.where = 0;  // every point coincides with its partner
  return r;
}

HausdorffResult combine(const Directed& ab, const Directed& ba) {
  HausdorffResult r;
  r.a_to_b = std::sqrt(ab.squared);
  r.b_to_a = std::sqrt(ba.squared);
  r.where_a = ab.where;
  r.where_b = ba.where;
  r.value = std::max(r.a_to_b, r.b_to_a);
  return r;
}

std::vector<Eigen::Index> shuffled(Eigen::Index n) {
  std::vector<Eigen::Index> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), Eigen::Index{0});
  geometry::seeded_shuffle(order, 0);
  return order;
}

}  // namespace

HausdorffResult vertex_hausdorff(const geometry::Vertices& A, const geometry::Vertices& B) {
  check(A, "A");
  check(B, "B");
  // The two directions are independent: the second runs on another thread when the sets are big
  // enough to pay for it (measured by tstn bench evaluation).
  auto one_way = [](const geometry::Vertices& P, const geometry::Vertices& Q) {
    const geometry::KdTree tree(Q);
    return directed(P, Q, tree, shuffled(P.rows()));
  };
  Directed ab, ba;
  if (A.rows() + B.rows() >= 4096 && std::thread::hardware_concurrency() > 1) {
    auto other = std::async(std::launch::async, one_way, std::cref(B), std::cref(A));
    ab = one_way(A, B);
    ba = other.get();
  } else {
    ab = one_way(A, B);
    ba = one_way(B, A);
  }
  return combine(ab, ba);
}

HausdorffResult vertex_hausdorff_brute_force(const geometry::Vertices& A, const geometry::Vertices& B) {
  check(A, "A");
  check(B, "B");
  auto directed_brute = [](const geometry::Vertices& P, const geometry::Vertices& Q) {
    Directed r;
    for (Eigen::Index i = 0; i < P.rows(); ++i) {
      double best = std::numeric_limits<double>::infinity();
      for (Eigen::Index j = 0; j < Q.rows(); ++j) best = std::min(best, (P.row(i) - Q.row(j)).squaredNorm());
      if (best > r.squared || r.where < 0) {
        r.squared = best;
        r.where = i;
      }
    }
    return r;
  };
  const Directed ab = directed_brute(A, B), ba = directed_brute(B, A);
  return combine(ab, ba);
}

FrameSeries vertex_hausdorff(const geometry::MeshSequence& A, const geometry::MeshSequence& B) {
  return per_frame(A, B, [](const geometry::Vertices& a, const geometry::Vertices& b) {
    return vertex_hausdorff(a, b).value;
  });
}

}  // namespace tstn::eval
