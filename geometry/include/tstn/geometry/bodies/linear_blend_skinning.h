// Linear blend skinning: v' = sum_j w_ij A_j v, where A_j maps joint j's rest frame to its posed
// frame (Magnenat-Thalmann et al. 1988; the skinning of SMPL without blend shapes).
#pragma once

#include <vector>

#include <Eigen/Geometry>
#include <Eigen/SparseCore>

#include "tstn/geometry/bodies/pose.h"
#include "tstn/geometry/bodies/skeleton.h"
#include "tstn/geometry/mesh/mesh.h"

namespace tstn::geometry {

// W  #V by #J skinning weights, rows summing to 1.
using SkinWeights = Eigen::SparseMatrix<double, Eigen::RowMajor>;

// The skinning transforms A_j: rest space to posed space, for joints at rest positions P.
// Throws tstn::InvalidInput when the pose's joint count differs from the skeleton's.
std::vector<Eigen::Isometry3d> skinning_transforms(const Skeleton& skeleton, const JointPositions& P,
                                                   const Pose& pose);

// Posed joint positions: the translation part of A_j applied to P.
JointPositions posed_joints(const Skeleton& skeleton, const JointPositions& P, const Pose& pose);

// rest  #V by 3 rest positions, P  #J by 3 rest joints, W  #V by #J weights.
Vertices linear_blend_skinning(const Vertices& rest, const Skeleton& skeleton,
                               const JointPositions& P, const SkinWeights& W, const Pose& pose);

}  // namespace tstn::geometry
