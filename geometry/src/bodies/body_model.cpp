#include "tstn/geometry/bodies/body_model.h"

#include <string>

#include "tstn/geometry/core/error.h"

namespace tstn::geometry {

Vertices BodyModel::posed_vertices(const Eigen::VectorXd& beta, const Pose& pose) const {
  return linear_blend_skinning(rest_vertices(beta), skeleton(), joints(beta), skin_weights(), pose);
}

std::vector<BodyModel::ShapeRange> BodyModel::shape_parameter_ranges() const {
  return std::vector<ShapeRange>(static_cast<std::size_t>(num_shape_parameters()));
}

void BodyModel::check_beta(const Eigen::VectorXd& beta) const {
  if (beta.size() > num_shape_parameters()) {
    throw InvalidInput("the " + name() + " body has " + std::to_string(num_shape_parameters()) +
                       " shape parameters but beta has " + std::to_string(beta.size()));
  }
  if (!beta.allFinite()) throw InvalidInput("beta has a NaN or infinite entry");
}

std::vector<int> dominant_joints(const SkinWeights& W) {
  std::vector<int> labels(static_cast<std::size_t>(W.rows()), 0);
  for (Eigen::Index v = 0; v < W.rows(); ++v) {
    double best = -1.0;
    for (SkinWeights::InnerIterator it(W, v); it; ++it) {
      if (it.value() > best || (it.value() == best && it.col() < labels[static_cast<std::size_t>(v)])) {
        best = it.value();
        labels[static_cast<std::size_t>(v)] = static_cast<int>(it.col());
      }
    }
  }
  return labels;
}

}  // namespace tstn::geometry
