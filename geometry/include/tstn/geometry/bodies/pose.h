// A body pose: one rotation per joint, relative to the rest pose and expressed in the joint's
// parent frame, plus a root translation. Rest frames are world-aligned (the SMPL convention), so the
// identity pose gives the rest mesh.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace tstn::geometry {

struct Pose {
  std::vector<Eigen::Quaterniond> rotations;               // #J local rotations
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();   // root displacement, metres

  static Pose identity(int num_joints) {
    Pose p;
    p.rotations.assign(static_cast<std::size_t>(num_joints), Eigen::Quaterniond::Identity());
    return p;
  }
};

}  // namespace tstn::geometry
