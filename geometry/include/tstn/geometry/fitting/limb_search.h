// A discrete search over the limbs' directions before the body-model fit's local steps: ICP does not
// swing a limb that starts far from its place in the scan (nothing near it pulls it), so each limb
// root (thighs, shins, upper arms, forearms, found by name and place in the tree) is turned in
// turn towards 42 directions spread over the sphere, and the direction whose symmetric, truncated
// nearest-point distance to the scan is lowest is kept.
#pragma once

#include "tstn/geometry/bodies/body_model.h"
#include "tstn/geometry/fitting/scan.h"
#include "tstn/geometry/fitting/similarity.h"

namespace tstn::geometry {

struct LimbSearchOptions {
  int samples = 1500;        // template vertices and scan points scored
  double truncation = 0.1;   // metres: a distance counts at most this much
};

// pose  the starting pose (#J rotations); returns it with the limb roots turned.
Pose search_limbs(const BodyModel& body, const Eigen::VectorXd& beta, const Pose& pose, const Similarity& placement,
                  const Scan& scan, const LimbSearchOptions& options = {});

}  // namespace tstn::geometry
