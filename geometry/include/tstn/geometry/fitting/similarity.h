// A similarity transform x -> s R x + t: how a body template is placed on a scan (its size, turn and
// position), before and around the body model's own shape and pose.
#pragma once

#include <Eigen/Core>

#include "tstn/geometry/mesh/mesh.h"

namespace tstn::geometry {

struct Similarity {
  double scale = 1.0;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();  // metres

  Eigen::Vector3d apply(const Eigen::Vector3d& x) const { return scale * (rotation * x) + translation; }
  // V  #V by 3; returns each row transformed.
  Vertices apply(const Vertices& V) const {
    Vertices out = (scale * (V * rotation.transpose())).eval();
    out.rowwise() += translation.transpose();
    return out;
  }
  Similarity inverse() const {
    Similarity inv;
    inv.scale = 1.0 / scale;
    inv.rotation = rotation.transpose();
    inv.translation = -inv.scale * (inv.rotation * translation);
    return inv;
  }
};

}  // namespace tstn::geometry
