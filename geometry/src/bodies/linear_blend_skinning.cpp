#include "tstn/geometry/bodies/linear_blend_skinning.h"

#include <string>

#include "tstn/geometry/core/error.h"

namespace tstn::geometry {

std::vector<Eigen::Isometry3d> skinning_transforms(const Skeleton& skeleton, const JointPositions& P,
                                                   const Pose& pose) {
  const int J = skeleton.size();
  if (static_cast<int>(pose.rotations.size()) != J || P.rows() != J) {
    throw InvalidInput("the pose has " + std::to_string(pose.rotations.size()) +
                       " rotations and the rest joints " + std::to_string(P.rows()) +
                       " rows, but the skeleton has " + std::to_string(J) + " joints");
  }
  std::vector<Eigen::Isometry3d> global(static_cast<std::size_t>(J));
  for (int j = 0; j < J; ++j) {
    const int p = skeleton.parents[static_cast<std::size_t>(j)];
    Eigen::Isometry3d local = Eigen::Isometry3d::Identity();
    local.linear() = pose.rotations[static_cast<std::size_t>(j)].normalized().toRotationMatrix();
    if (p < 0) {
      local.translation() = P.row(j).transpose() + pose.translation;
      global[static_cast<std::size_t>(j)] = local;
    } else {
      local.translation() = (P.row(j) - P.row(p)).transpose();
      global[static_cast<std::size_t>(j)] = global[static_cast<std::size_t>(p)] * local;
    }
  }
  // A_j = G_j * translate(-P_j): rest-space points relative to the joint, then posed.
  for (int j = 0; j < J; ++j) {
    auto& A = global[static_cast<std::size_t>(j)];
    A.translation() -= A.linear() * P.row(j).transpose();
  }
  return global;
}

JointPositions posed_joints(const Skeleton& skeleton, const JointPositions& P, const Pose& pose) {
  const auto A = skinning_transforms(skeleton, P, pose);
  JointPositions out(P.rows(), 3);
  for (Eigen::Index j = 0; j < P.rows(); ++j) {
    out.row(j) = (A[static_cast<std::size_t>(j)] * P.row(j).transpose()).transpose();
  }
  return out;
}

Vertices linear_blend_skinning(const Vertices& rest, const Skeleton& skeleton,
                               const JointPositions& P, const SkinWeights& W, const Pose& pose) {
  if (W.rows() != rest.rows() || W.cols() != skeleton.size()) {
    throw InvalidInput("skinning weights are " + std::to_string(W.rows()) + " by " +
                       std::to_string(W.cols()) + " but the mesh has " +
                       std::to_string(rest.rows()) + " vertices and the skeleton " +
                       std::to_string(skeleton.size()) + " joints");
  }
  const auto A = skinning_transforms(skeleton, P, pose);
  std::vector<Eigen::Matrix<double, 3, 4>> M(A.size());
  for (std::size_t j = 0; j < A.size(); ++j) M[j] = A[j].matrix().topRows<3>();
  Vertices out(rest.rows(), 3);
  for (Eigen::Index v = 0; v < rest.rows(); ++v) {
    Eigen::Matrix<double, 3, 4> blend = Eigen::Matrix<double, 3, 4>::Zero();
    for (SkinWeights::InnerIterator it(W, v); it; ++it) blend += it.value() * M[static_cast<std::size_t>(it.col())];
    out.row(v) = (blend.leftCols<3>() * rest.row(v).transpose() + blend.col(3)).transpose();
  }
  return out;
}

}  // namespace tstn::geometry
