// The body rig a structured generator poses its identity with (docs/design.md, Network: a structured
// output): the template's skeleton, skinning weights, a joint regressor that gives any identity's
// joints from its rest vertices, and the template's mean rest. Plain Eigen, so that the code that
// builds it from a body model (tstn/network/dataset/body_rig.h) needs no libtorch header.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "tstn/geometry/mesh/mesh.h"

namespace tstn::network {

struct SkinningRig {
  std::vector<int> parents;          // #J, parents[j] < j, -1 for the root (joint 0 only)
  Eigen::MatrixXd weights;           // #V by #J skinning weights, rows summing to 1
  Eigen::MatrixXd joint_regressor;   // #J by #V, rows summing to 1: joints = R * rest vertices
  geometry::Vertices template_rest;  // #V by 3, the mean shape at rest (the pose estimate's reference)
  // 3 #V by K orthonormal columns (entry 3 v + c), the directions in which the body's rest shapes
  // differ from template_rest (geometry/bodies/shape_basis.h); a carry_source generator estimates the
  // source's rest in them. May be empty.
  Eigen::MatrixXd shape_basis;

  int num_joints() const { return static_cast<int>(parents.size()); }
  // Throws tstn::InvalidInput naming what is inconsistent (sizes, a parent after its child, weights
  // that are negative or do not sum to 1, a regressor row that does not sum to 1, non-finite values,
  // a shape basis of the wrong size or whose columns are not orthonormal).
  void validate(Eigen::Index num_vertices) const;
};

}  // namespace tstn::network
