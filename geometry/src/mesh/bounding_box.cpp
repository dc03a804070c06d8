#include "tstn/geometry/mesh/bounding_box.h"

namespace tstn::geometry {

void BoundingBox::extend(const Eigen::RowVector3d& p) {
  if (empty) {
    min = max = p;
    empty = false;
    return;
  }
  min = min.cwiseMin(p);
  max = max.cwiseMax(p);
}

BoundingBox bounding_box(const Vertices& V) {
  BoundingBox box;
  if (V.rows() == 0) return box;
  box.min = V.colwise().minCoeff();
  box.max = V.colwise().maxCoeff();
  box.empty = false;
  return box;
}

BoundingBox bounding_box(const MeshSequence& sequence) {
  BoundingBox box;
  for (const Vertices& V : sequence.frames) {
    const BoundingBox frame_box = bounding_box(V);
    if (frame_box.empty) continue;
    box.extend(frame_box.min);
    box.extend(frame_box.max);
  }
  return box;
}

}  // namespace tstn::geometry
