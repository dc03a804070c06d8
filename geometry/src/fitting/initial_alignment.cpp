#include "tstn/geometry/fitting/initial_alignment.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "tstn/geometry/core/error.h"
#include "tstn/geometry/fitting/internal/correspondences.h"
#include "tstn/geometry/mesh/kd_tree.h"

namespace tstn::geometry {
namespace {

// About n rows of V, evenly spread in space.
Vertices spread_sample(const Vertices& V, int n) {
  const std::vector<Eigen::Index> rows = internal::even_samples(V, std::max(1, n));
  Vertices out(static_cast<Eigen::Index>(rows.size()), 3);
  for (std::size_t i = 0; i < rows.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = V.row(rows[i]);
  return out;
}

// Principal axes as columns, largest variance first, and the centroid.
struct Axes {
  Eigen::Matrix3d axes;
  Eigen::Vector3d centre;
};
Axes principal_axes(const Vertices& V) {
  Axes a;
  a.centre = V.colwise().mean().transpose();
  const Vertices D = V.rowwise() - a.centre.transpose();
  const Eigen::Matrix3d cov = D.transpose() * D;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  for (int k = 0; k < 3; ++k) a.axes.col(k) = eig.eigenvectors().col(2 - k);
  return a;
}

// The candidate turns: signed permutations of the template's axes onto the scan's with det +1, or,
// with an up direction, eight turns about it.
std::vector<Eigen::Matrix3d> candidate_turns(const Axes& tmpl, const Axes& scan, const Eigen::Vector3d& up) {
  std::vector<Eigen::Matrix3d> turns;
  if (up.squaredNorm() > 0.0) {
    const Eigen::Matrix3d lift = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitY(), up.normalized()).toRotationMatrix();
    for (int k = 0; k < 8; ++k) {
      turns.push_back(lift * Eigen::AngleAxisd(k * M_PI / 4.0, Eigen::Vector3d::UnitY()).toRotationMatrix());
    }
    return turns;
  }
  int perm[3] = {0, 1, 2};
  do {
    for (int signs = 0; signs < 8; ++signs) {
      Eigen::Matrix3d R = Eigen::Matrix3d::Zero();
      for (int k = 0; k < 3; ++k) {
        const double s = (signs >> k) & 1 ? -1.0 : 1.0;
        R += s * scan.axes.col(perm[k]) * tmpl.axes.col(k).transpose();
      }
      if (R.determinant() > 0.0) turns.push_back(R);
    }
  } while (std::next_permutation(perm, perm + 3));
  return turns;
}

double extent_along(const Vertices& V, const Eigen::Vector3d& axis) {
  const Eigen::VectorXd h = V * axis;
  return h.maxCoeff() - h.minCoeff();
}

// Mean of the smallest 90 % of the values.
double trimmed_mean(std::vector<double> d) {
  if (d.empty()) return 0.0;
  const std::size_t keep = std::max<std::size_t>(1, d.size() * 9 / 10);
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(keep - 1), d.end());
  double sum = 0.0;
  for (std::size_t i = 0; i < keep; ++i) sum += d[i];
  return sum / static_cast<double>(keep);
}

// Similarity ICP from `start`: symmetric nearest-point pairs, the worst 10 % dropped, Umeyama.
AlignmentCandidate refine(const Vertices& T, const Vertices& S, const KdTree& scan_tree, Similarity start, int iterations) {
  AlignmentCandidate c{start, 0.0};
  std::vector<double> dist;
  for (int it = 0; it <= iterations; ++it) {
    const Vertices moved = c.transform.apply(T);
    const KdTree moved_tree(moved);
    struct Pair {
      Eigen::Index t;
      Eigen::Vector3d target;
      double d;
    };
    std::vector<Pair> pairs;
    pairs.reserve(static_cast<std::size_t>(T.rows() + S.rows()));
    dist.clear();
    for (Eigen::Index i = 0; i < T.rows(); ++i) {
      const auto n = scan_tree.nearest(moved.row(i).transpose());
      pairs.push_back({i, S.row(n.index).transpose(), std::sqrt(n.squared_distance)});
    }
    for (Eigen::Index j = 0; j < S.rows(); ++j) {
      const auto n = moved_tree.nearest(S.row(j).transpose());
      pairs.push_back({n.index, S.row(j).transpose(), std::sqrt(n.squared_distance)});
    }
    for (const Pair& p : pairs) dist.push_back(p.d);
    c.score = trimmed_mean(dist);
    if (it == iterations) break;
    std::vector<double> sorted = dist;
    const std::size_t cut = sorted.size() * 9 / 10;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(cut), sorted.end());
    const double limit = sorted[cut];
    std::vector<const Pair*> kept;
    for (const Pair& p : pairs) {
      if (p.d <= limit) kept.push_back(&p);
    }
    Eigen::Matrix3Xd src(3, static_cast<Eigen::Index>(kept.size())), dst(3, static_cast<Eigen::Index>(kept.size()));
    for (std::size_t k = 0; k < kept.size(); ++k) {
      src.col(static_cast<Eigen::Index>(k)) = T.row(kept[k]->t).transpose();
      dst.col(static_cast<Eigen::Index>(k)) = kept[k]->target;
    }
    const Eigen::Matrix4d M = Eigen::umeyama(src, dst, true);
    const double s = std::cbrt(M.topLeftCorner<3, 3>().determinant());
    if (!(s > 0.0) || !M.allFinite()) break;
    c.transform.scale = s;
    c.transform.rotation = M.topLeftCorner<3, 3>() / s;
    c.transform.translation = M.topRightCorner<3, 1>();
  }
  return c;
}

}  // namespace

InitialAlignment initial_alignment(const Vertices& template_vertices, const Scan& scan, const InitialAlignmentOptions& options) {
  if (!options.up.allFinite()) throw InvalidInput("the scan's up direction is not finite", {scan.name});
  const Vertices T = spread_sample(template_vertices, options.samples);
  const Vertices S = spread_sample(scan.points, options.samples);
  const Axes ta = principal_axes(T), sa = principal_axes(S);
  const KdTree scan_tree(S);
  const double template_height = extent_along(T, Eigen::Vector3d::UnitY());
  InitialAlignment result;
  std::vector<AlignmentCandidate> all;
  for (const Eigen::Matrix3d& R : candidate_turns(ta, sa, options.up)) {
    Similarity start;
    start.rotation = R;
    start.scale = extent_along(S, R * Eigen::Vector3d::UnitY()) / std::max(template_height, 1e-9);
    start.translation = sa.centre - start.scale * (R * ta.centre);
    all.push_back(refine(T, S, scan_tree, start, options.iterations));
  }
  result.candidates = static_cast<int>(all.size());
  std::sort(all.begin(), all.end(), [](const AlignmentCandidate& a, const AlignmentCandidate& b) { return a.score < b.score; });
  result.best = all.front();
  // The other facing: the best turned half about its own up axis, through the template's centre.
  Similarity flipped = result.best.transform;
  const Eigen::Vector3d up = flipped.rotation * Eigen::Vector3d::UnitY();
  const Eigen::Vector3d centre = flipped.apply(ta.centre);
  flipped.rotation = Eigen::AngleAxisd(M_PI, up).toRotationMatrix() * flipped.rotation;
  flipped.translation = centre - flipped.scale * (flipped.rotation * ta.centre);
  result.other_facing = refine(T, S, scan_tree, flipped, options.iterations);
  return result;
}

}  // namespace tstn::geometry
