// A linear joint regressor for a body model: each joint as a fixed affine combination of a few rest
// vertices near it, J = R V, as SMPL's J_regressor does. It lets a network pose any identity from
// its rest mesh alone (tstn/network/model/skinning.h), without the shape parameters that made it.
// Fitted by least squares over shapes drawn across the model's range, each row constrained to sum
// to 1 (so that it commutes with translation), with a small ridge toward the uniform average.
#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "tstn/geometry/bodies/body_model.h"

namespace tstn::geometry {

struct JointRegressorOptions {
  int samples = 160;         // shapes fitted on (the mean shape first)
  int held_out = 8;          // further shapes the error is measured on
  // Rest vertices per joint, the nearest to it at the mean shape (at most all of them). On
  // MakeHuman at 2,000 vertices, 48 of them on 48 shapes gave 4.8 mm rms (15.9 at most) on held-out
  // shapes, 128 on 96 shapes 1.5 mm (5.5), and these 1.2 mm (5.4).
  int neighbours = 256;
  double beta_range = 0.0;   // shape parameters drawn from [-range, range]; 0: 0.4 for makehuman, 1.5 else
  double ridge = 1e-6;       // relative to the mean diagonal of the normal equations
  std::uint64_t seed = 1;
};

struct JointRegressor {
  Eigen::MatrixXd R;         // #J by #V, rows summing to 1, `neighbours` non-zeros per row
  double max_error = 0;      // metres, the largest joint error on the held-out shapes
  double rms_error = 0;      // metres, over joints and held-out shapes
};

// Throws tstn::InvalidInput when `neighbours` or `samples` is below 1.
JointRegressor fit_joint_regressor(const BodyModel& body, const JointRegressorOptions& options = {});

}  // namespace tstn::geometry
