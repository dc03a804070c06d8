// Axis-aligned bounding boxes of meshes and sequences.
#pragma once

#include <Eigen/Core>

#include "tstn/geometry/mesh/mesh.h"
#include "tstn/geometry/mesh/mesh_sequence.h"

namespace tstn::geometry {

struct BoundingBox {
  Eigen::RowVector3d min = Eigen::RowVector3d::Constant(0.0);  // metres
  Eigen::RowVector3d max = Eigen::RowVector3d::Constant(0.0);  // metres
  bool empty = true;  // true when it bounds nothing

  Eigen::RowVector3d extent() const { return max - min; }
  double diagonal() const { return extent().norm(); }
  Eigen::RowVector3d center() const { return 0.5 * (min + max); }
  // Grows the box to contain p.
  void extend(const Eigen::RowVector3d& p);
};

// V  #V by 3 positions; an empty V gives an empty box.
BoundingBox bounding_box(const Vertices& V);
// The box around every frame of a sequence.
BoundingBox bounding_box(const MeshSequence& sequence);

}  // namespace tstn::geometry
