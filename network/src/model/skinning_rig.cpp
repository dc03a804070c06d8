#include "tstn/network/model/skinning_rig.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "tstn/geometry/core/error.h"

namespace tstn::network {

void SkinningRig::validate(Eigen::Index num_vertices) const {
  const Eigen::Index J = num_joints();
  if (J < 1) throw InvalidInput("the rig has no joints");
  for (Eigen::Index j = 0; j < J; ++j) {
    const int p = parents[static_cast<std::size_t>(j)];
    if ((j == 0) != (p < 0) || p >= j) {
      throw InvalidInput("the rig's joint " + std::to_string(j) + " has parent " + std::to_string(p) +
                         "; parents must precede their children, and only joint 0 is the root");
    }
  }
  if (weights.rows() != num_vertices || weights.cols() != J || joint_regressor.rows() != J ||
      joint_regressor.cols() != num_vertices || template_rest.rows() != num_vertices) {
    throw InvalidInput("the rig's weights are " + std::to_string(weights.rows()) + " by " + std::to_string(weights.cols()) +
                       ", its joint regressor " + std::to_string(joint_regressor.rows()) + " by " +
                       std::to_string(joint_regressor.cols()) + " and its rest " + std::to_string(template_rest.rows()) +
                       " vertices, for " + std::to_string(num_vertices) + " vertices and " + std::to_string(J) + " joints");
  }
  if (shape_basis.cols() > 0 && shape_basis.rows() != 3 * num_vertices) {
    throw InvalidInput("the rig's shape basis has " + std::to_string(shape_basis.rows()) + " rows, for " +
                       std::to_string(num_vertices) + " vertices (3 each)");
  }
  if (!weights.allFinite() || !joint_regressor.allFinite() || !template_rest.allFinite() || !shape_basis.allFinite()) {
    throw InvalidInput("the rig holds a non-finite number");
  }
  if (weights.minCoeff() < 0) throw InvalidInput("the rig's skinning weights include a negative one");
  // Tolerances for a rig stored as float32 (a checkpoint's buffers): each entry rounds by about
  // 6e-8 of its magnitude.
  for (Eigen::Index v = 0; v < num_vertices; ++v) {
    if (std::abs(weights.row(v).sum() - 1.0) > 1e-5) {
      throw InvalidInput("the rig's skinning weights of vertex " + std::to_string(v) + " sum to " +
                         std::to_string(weights.row(v).sum()) + ", not 1");
    }
  }
  if (shape_basis.cols() > 0) {
    const Eigen::MatrixXd gram = shape_basis.transpose() * shape_basis;
    const double off = (gram - Eigen::MatrixXd::Identity(gram.rows(), gram.cols())).cwiseAbs().maxCoeff();
    if (off > 1e-4) {
      throw InvalidInput("the rig's shape basis is not orthonormal (its Gram matrix is " + std::to_string(off) +
                         " from the identity)");
    }
  }
  for (Eigen::Index j = 0; j < J; ++j) {
    if (std::abs(joint_regressor.row(j).sum() - 1.0) > 1e-5 * std::max(1.0, joint_regressor.row(j).cwiseAbs().sum())) {
      throw InvalidInput("the rig's joint regressor row " + std::to_string(j) + " sums to " +
                         std::to_string(joint_regressor.row(j).sum()) + ", not 1");
    }
  }
}

}  // namespace tstn::network
