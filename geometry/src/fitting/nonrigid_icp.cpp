#include "tstn/geometry/fitting/nonrigid_icp.h"

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <vector>

#include "tstn/geometry/core/error.h"
#include "tstn/geometry/core/log.h"
#include "tstn/geometry/fitting/internal/correspondences.h"
#include "tstn/geometry/mesh/bounding_box.h"
#include "tstn/geometry/mesh/edges.h"
#include "tstn/geometry/mesh/normals.h"

namespace tstn::geometry {
namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;

constexpr double kReferenceVertices = 2000.0;  // the template size the stiffness schedule is given for

// The normal matrix's fixed pattern: a full 4 x 4 block for every vertex and every edge, so that the
// sparsity analysis is done once for all solves (explicit zeros are kept by setFromTriplets).
void add_pattern(std::vector<Eigen::Triplet<double>>& t, const Edges& E, Eigen::Index n) {
  auto block = [&](Eigen::Index a, Eigen::Index b) {
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) t.emplace_back(4 * a + r, 4 * b + c, 0.0);
    }
  };
  for (Eigen::Index i = 0; i < n; ++i) block(i, i);
  for (Eigen::Index e = 0; e < E.rows(); ++e) {
    block(E(e, 0), E(e, 1));
    block(E(e, 1), E(e, 0));
  }
}

// The normal equations A T = b of one step, in the triplets of A (the pattern's, then the terms
// summed into them) and b (4n by 3), over the affine transforms T of the n vertices.
struct NormalSystem {
  std::vector<Eigen::Triplet<double>> t;
  Eigen::MatrixXd b;
};

// Stiffness: alpha^2 G^2 on each edge's difference of transforms, G = diag(1, 1, 1, gamma). The
// stiffness term sums edge differences, which for an even mesh does not depend on its resolution;
// the data term sums vertices, which grows with it. Above 2000 vertices the stiffness grows with
// the count (at 13,380 vertices unscaled, it followed 2 mm of scan noise); below, it is left as
// given (scaled down, a 600-vertex template slid on the scan).
void add_stiffness(NormalSystem& sys, const Edges& E, Eigen::Index n, double alpha, double gamma) {
  const Eigen::Vector4d G2(1.0, 1.0, 1.0, gamma * gamma);
  const double a2 = alpha * alpha * std::max(1.0, static_cast<double>(n) / kReferenceVertices);
  for (Eigen::Index e = 0; e < E.rows(); ++e) {
    const Eigen::Index i = E(e, 0), j = E(e, 1);
    for (int r = 0; r < 4; ++r) {
      sys.t.emplace_back(4 * i + r, 4 * i + r, a2 * G2(r));
      sys.t.emplace_back(4 * j + r, 4 * j + r, a2 * G2(r));
      sys.t.emplace_back(4 * i + r, 4 * j + r, -a2 * G2(r));
      sys.t.emplace_back(4 * j + r, 4 * i + r, -a2 * G2(r));
    }
  }
}

// One data row: the point blended from `corners` vertices v with weights w, transformed, should
// reach u (normalised coordinates), at `weight`.
void add_data_row(NormalSystem& sys, const Vertices& Xs, const Eigen::Index* v, const double* w, int corners,
                  const Eigen::RowVector3d& u, double weight) {
  for (int k = 0; k < corners; ++k) {
    if (w[k] == 0.0) continue;
    const Eigen::Vector4d dk(Xs(v[k], 0), Xs(v[k], 1), Xs(v[k], 2), 1.0);
    sys.b.block<4, 3>(4 * v[k], 0) += weight * w[k] * dk * u;
    for (int l = 0; l < corners; ++l) {
      if (w[l] == 0.0) continue;
      const Eigen::Vector4d dl(Xs(v[l], 0), Xs(v[l], 1), Xs(v[l], 2), 1.0);
      const Eigen::Matrix4d m = weight * w[k] * w[l] * dk * dl.transpose();
      for (int r = 0; r < 4; ++r) {
        for (int c = 0; c < 4; ++c) sys.t.emplace_back(4 * v[k] + r, 4 * v[l] + c, m(r, c));
      }
    }
  }
}

// Data: each template vertex towards its scan pair, and each scan sample towards its point on the
// template, the scan's side weighted to scan_weight of the template's in all.
void add_data(NormalSystem& sys, const Vertices& Xs, const std::vector<internal::TemplateToScan>& t2s,
              const std::vector<internal::ScanToTemplate>& s2t, const Scan& scan, const Eigen::RowVector3d& centre,
              double size, double scan_weight_share) {
  for (const auto& c : t2s) {
    const Eigen::Index v[1] = {c.vertex};
    const double w[1] = {1.0};
    add_data_row(sys, Xs, v, w, 1, (c.target.transpose() - centre) / size, 1.0);
  }
  const double scan_weight = s2t.empty() ? 0.0
                                         : scan_weight_share * static_cast<double>(std::max<std::size_t>(t2s.size(), 1)) /
                                               static_cast<double>(s2t.size());
  for (const auto& c : s2t) {
    const Eigen::Index v[3] = {c.corners(0), c.corners(1), c.corners(2)};
    const double w[3] = {c.barycentric(0), c.barycentric(1), c.barycentric(2)};
    add_data_row(sys, Xs, v, w, 3, (scan.points.row(c.point) - centre) / size, scan_weight);
  }
}

// A faint pull of every transform towards the identity, eps: unpaired parts stay, paired ones do
// not slide.
void add_stay(NormalSystem& sys, Eigen::Index n, double eps) {
  for (Eigen::Index i = 0; i < n; ++i) {
    for (int r = 0; r < 4; ++r) sys.t.emplace_back(4 * i + r, 4 * i + r, eps);
    sys.b.block<3, 3>(4 * i, 0) += eps * Eigen::Matrix3d::Identity();
  }
}

}  // namespace

NonrigidIcpResult nonrigid_icp(const Mesh& source, const Scan& scan, const SurfaceSearch& search, const NonrigidIcpOptions& o) {
  const Eigen::Index n = source.V.rows();
  const Edges E = edges(source.F);
  // Normalised coordinates: centred on the template, its bounding-box diagonal 1.
  const BoundingBox box = bounding_box(source.V);
  const Eigen::RowVector3d centre = 0.5 * (box.min + box.max);
  const double size = std::max((box.max - box.min).norm(), 1e-9);
  const Vertices Xs = (source.V.rowwise() - centre) / size;

  std::vector<Eigen::Triplet<double>> pattern;
  add_pattern(pattern, E, n);
  SparseMatrix A(4 * n, 4 * n);
  A.setFromTriplets(pattern.begin(), pattern.end());
  Eigen::SimplicialLDLT<SparseMatrix> solver;
  solver.analyzePattern(A);
  // The vertices that transforms T (4n by 3) give, in normalised coordinates.
  auto deformed = [&](const Eigen::MatrixXd& T) {
    Vertices V(n, 3);
    for (Eigen::Index i = 0; i < n; ++i) {
      V.row(i) = Xs.row(i) * T.block<3, 3>(4 * i, 0) + T.row(4 * i + 3);
    }
    return V;
  };

  NonrigidIcpResult result;
  Vertices current = source.V;
  internal::PairRules rules;
  rules.max_distance = o.max_distance;
  rules.max_normal_angle = o.max_normal_angle;
  rules.oriented = scan.oriented;
  const auto all = internal::spread_indices(n, n);
  const auto pts = internal::even_samples(scan.points, o.scan_samples);
  for (double alpha : o.stiffness) {
    for (int it = 0; it < o.iterations_per_stiffness; ++it) {
      const Vertices N = vertex_normals(current, source.F);
      const auto t2s = internal::pair_template_to_scan(current, N, all, search, rules);
      const auto s2t = internal::pair_scan_to_template(scan, pts, Mesh{current, source.F}, rules);
      NormalSystem sys{pattern, Eigen::MatrixXd::Zero(4 * n, 3)};
      add_stiffness(sys, E, n, alpha, o.gamma);
      add_data(sys, Xs, t2s, s2t, scan, centre, size, o.scan_weight);
      add_stay(sys, n, o.stay);
      A.setFromTriplets(sys.t.begin(), sys.t.end());
      solver.factorize(A);
      if (solver.info() != Eigen::Success) {
        throw InvalidInput("non-rigid ICP: the normal equations could not be factorised at stiffness " +
                               std::to_string(alpha),
                           {}, "the template or the scan is degenerate (repeated vertices, faces of no area); "
                               "clean it, or fit with the body model alone");
      }
      const Vertices moved = (deformed(solver.solve(sys.b)) * size).rowwise() + centre;
      const double step = (moved - current).rowwise().norm().maxCoeff();
      current = moved;
      ++result.iterations;
      result.last_pairs = static_cast<double>(t2s.size()) / static_cast<double>(std::max<Eigen::Index>(n, 1));
      log::debug("nicp alpha ", alpha, " iteration ", it, ": ", t2s.size(), " + ", s2t.size(), " pairs, largest move ", step, " m");
      if (step < 1e-4) break;
    }
  }
  result.vertices = current;
  return result;
}

}  // namespace tstn::geometry
