#include "tstn/geometry/bodies/joint_regressor.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <vector>

#include <Eigen/Dense>

#include "tstn/geometry/bodies/internal/draw_beta.h"
#include "tstn/geometry/core/error.h"

namespace tstn::geometry {
namespace {

// The `count` vertices of V nearest to p, nearest first.
std::vector<Eigen::Index> nearest_vertices(const Vertices& V, const Eigen::RowVector3d& p, int count) {
  std::vector<Eigen::Index> order(static_cast<std::size_t>(V.rows()));
  std::iota(order.begin(), order.end(), Eigen::Index{0});
  const Eigen::VectorXd d = (V.rowwise() - p).rowwise().squaredNorm();
  std::partial_sort(order.begin(), order.begin() + count, order.end(),
                    [&d](Eigen::Index a, Eigen::Index b) { return d(a) < d(b) || (d(a) == d(b) && a < b); });
  order.resize(static_cast<std::size_t>(count));
  return order;
}

}  // namespace

JointRegressor fit_joint_regressor(const BodyModel& body, const JointRegressorOptions& options) {
  if (options.samples < 1 || options.neighbours < 1 || options.held_out < 0) {
    throw InvalidInput("the joint regressor needs at least one sample and one neighbour per joint");
  }
  const Eigen::Index V = body.num_vertices();
  const int J = body.skeleton().size(), K = static_cast<int>(std::min<Eigen::Index>(options.neighbours, V));
  const double range = options.beta_range > 0 ? options.beta_range : body.name() == "makehuman" ? 0.4 : 1.5;
  std::mt19937_64 g(options.seed);
  std::vector<Vertices> rests;
  std::vector<JointPositions> joints;
  for (int s = 0; s < options.samples + options.held_out; ++s) {
    const Eigen::VectorXd beta = s == 0 ? Eigen::VectorXd::Zero(body.num_shape_parameters()) : internal::draw_beta(body, range, g);
    rests.push_back(body.rest_vertices(beta));
    joints.push_back(body.joints(beta));
  }
  JointRegressor out;
  out.R = Eigen::MatrixXd::Zero(J, V);
  for (int j = 0; j < J; ++j) {
    const auto near = nearest_vertices(rests[0], joints[0].row(j), K);
    // Rows: every sample's x, y and z; columns: the neighbours.
    Eigen::MatrixXd A(3 * options.samples, K);
    Eigen::VectorXd b(3 * options.samples);
    for (int s = 0; s < options.samples; ++s) {
      for (int c = 0; c < 3; ++c) {
        for (int k = 0; k < K; ++k) A(3 * s + c, k) = rests[static_cast<std::size_t>(s)](near[static_cast<std::size_t>(k)], c);
        b(3 * s + c) = joints[static_cast<std::size_t>(s)](j, c);
      }
    }
    // min |A r - b|^2 + lambda |r - u|^2 subject to sum(r) = 1, through its KKT system.
    const Eigen::MatrixXd AtA = A.transpose() * A;
    const double lambda = options.ridge * AtA.diagonal().mean() + 1e-15;
    const Eigen::VectorXd u = Eigen::VectorXd::Constant(K, 1.0 / K);
    Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(K + 1, K + 1);
    kkt.topLeftCorner(K, K) = 2.0 * (AtA + lambda * Eigen::MatrixXd::Identity(K, K));
    kkt.block(0, K, K, 1).setOnes();
    kkt.block(K, 0, 1, K).setOnes();
    Eigen::VectorXd rhs(K + 1);
    rhs.head(K) = 2.0 * (A.transpose() * b + lambda * u);
    rhs(K) = 1.0;
    const Eigen::VectorXd r = kkt.fullPivLu().solve(rhs).head(K);
    for (int k = 0; k < K; ++k) out.R(j, near[static_cast<std::size_t>(k)]) = r(k);
  }
  double sum = 0;
  int count = 0;
  for (int s = options.samples; s < options.samples + options.held_out; ++s) {
    const Eigen::MatrixXd predicted = out.R * rests[static_cast<std::size_t>(s)];
    for (int j = 0; j < J; ++j) {
      const double e = (predicted.row(j) - joints[static_cast<std::size_t>(s)].row(j)).norm();
      out.max_error = std::max(out.max_error, e);
      sum += e * e;
      ++count;
    }
  }
  out.rms_error = count > 0 ? std::sqrt(sum / count) : 0.0;
  return out;
}

}  // namespace tstn::geometry
