// Shape parameters drawn uniformly from [-range, range], each of a body's parameters in turn: the
// shapes the joint regressor and the shape basis are fitted on.
#pragma once

#include <random>

#include <Eigen/Core>

#include "tstn/geometry/bodies/body_model.h"

namespace tstn::geometry::internal {

inline Eigen::VectorXd draw_beta(const BodyModel& body, double range, std::mt19937_64& g) {
  std::uniform_real_distribution<double> u(-range, range);
  Eigen::VectorXd beta(body.num_shape_parameters());
  for (Eigen::Index k = 0; k < beta.size(); ++k) beta(k) = u(g);
  return beta;
}

}  // namespace tstn::geometry::internal
