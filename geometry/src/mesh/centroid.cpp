#include "tstn/geometry/mesh/centroid.h"

#include <Eigen/Geometry>

#include "tstn/geometry/core/error.h"

namespace tstn::geometry {

Eigen::RowVector3d centroid(const Vertices& V) {
  if (V.rows() == 0) throw InvalidInput("the centroid of an empty vertex set is undefined");
  return V.colwise().mean();
}

Eigen::RowVector3d surface_centroid(const Vertices& V, const Faces& F) {
  Eigen::RowVector3d sum = Eigen::RowVector3d::Zero();
  double total = 0.0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::RowVector3d a = V.row(F(f, 0));
    const Eigen::RowVector3d b = V.row(F(f, 1));
    const Eigen::RowVector3d c = V.row(F(f, 2));
    const double area = 0.5 * (b - a).cross(c - a).norm();
    sum += area * (a + b + c) / 3.0;
    total += area;
  }
  if (total <= 0.0) {
    throw InvalidInput("the surface centroid is undefined: the mesh has zero area");
  }
  return sum / total;
}

MeshSequence align_centroids(const MeshSequence& reference, const MeshSequence& moved) {
  if (reference.num_frames() != moved.num_frames()) {
    throw InvalidInput("the truth has " + std::to_string(reference.num_frames()) + " frames, the prediction " +
                       std::to_string(moved.num_frames()));
  }
  MeshSequence out = moved;
  for (std::size_t t = 0; t < out.frames.size(); ++t) {
    if (out.frames[t].rows() == 0 || reference.frames[t].rows() == 0) continue;
    out.frames[t].rowwise() += centroid(reference.frames[t]) - centroid(out.frames[t]);
  }
  return out;
}

}  // namespace tstn::geometry
