#include "tstn/geometry/bodies/shape_basis.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/Dense>

#include "tstn/geometry/bodies/internal/draw_beta.h"
#include "tstn/geometry/core/error.h"

namespace tstn::geometry {
namespace {

// A rest mesh's offset from the mean shape as one 3 #V column, its mean (a translation) removed.
Eigen::VectorXd offset_column(const Vertices& rest, const Vertices& mean) {
  Vertices d = rest - mean;
  d.rowwise() -= d.colwise().mean();
  Eigen::VectorXd column(3 * d.rows());
  for (Eigen::Index v = 0; v < d.rows(); ++v) column.segment<3>(3 * v) = d.row(v).transpose();
  return column;
}

}  // namespace

ShapeBasis fit_shape_basis(const BodyModel& body, const ShapeBasisOptions& options) {
  if (options.samples < 1 || options.max_components < 1 || options.held_out < 0) {
    throw InvalidInput("the shape basis needs at least one sample and one component");
  }
  const Eigen::Index V = body.num_vertices();
  const double range = options.beta_range > 0 ? options.beta_range : body.name() == "makehuman" ? 0.5 : 1.8;
  std::mt19937_64 g(options.seed);
  const Vertices mean = body.rest_vertices(Eigen::VectorXd::Zero(body.num_shape_parameters()));
  Eigen::MatrixXd offsets(3 * V, options.samples);
  for (int s = 0; s < options.samples; ++s) offsets.col(s) = offset_column(body.rest_vertices(internal::draw_beta(body, range, g)), mean);
  const Eigen::BDCSVD<Eigen::MatrixXd> svd(offsets, Eigen::ComputeThinU);
  const Eigen::VectorXd energy = svd.singularValues().array().square();
  const double total = energy.sum();
  int K = 0;
  double kept = 0;
  while (K < std::min<Eigen::Index>(options.max_components, energy.size()) && energy(K) > 1e-12 * total &&
         (K == 0 || kept < options.energy * total)) {
    kept += energy(K++);
  }
  ShapeBasis out;
  out.basis = svd.matrixU().leftCols(K);
  double sum = 0;
  for (int s = 0; s < options.held_out; ++s) {
    const Eigen::VectorXd d = offset_column(body.rest_vertices(internal::draw_beta(body, range, g)), mean);
    const Eigen::VectorXd e = d - out.basis * (out.basis.transpose() * d);
    for (Eigen::Index v = 0; v < V; ++v) {
      const double n = e.segment<3>(3 * v).norm();
      out.max_error = std::max(out.max_error, n);
      sum += n * n;
    }
  }
  out.rms_error = options.held_out > 0 ? std::sqrt(sum / (static_cast<double>(options.held_out) * V)) : 0.0;
  return out;
}

}  // namespace tstn::geometry
