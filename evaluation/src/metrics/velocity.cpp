#include "tstn/evaluation/metrics/velocity.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Geometry>

#include "tstn/geometry/core/error.h"

namespace tstn::eval {

VelocityError velocity_error(const geometry::MeshSequence& truth, const geometry::MeshSequence& prediction,
                             const VelocityOptions& options) {
  if (truth.num_frames() != prediction.num_frames() || truth.num_frames() < 2) {
    throw InvalidInput("velocity needs two sequences of the same length of at least 2 frames, got " +
                       std::to_string(truth.num_frames()) + " and " + std::to_string(prediction.num_frames()));
  }
  if (truth.num_vertices() != prediction.num_vertices()) {
    throw InvalidInput("the truth has " + std::to_string(truth.num_vertices()) + " vertices, the prediction " +
                       std::to_string(prediction.num_vertices()));
  }
  VelocityError r;
  double l2 = 0.0, angle = 0.0;
  constexpr double kDegrees = 180.0 / M_PI;
  for (std::size_t t = 1; t < truth.frames.size(); ++t) {
    const geometry::Vertices d = truth.frames[t] - truth.frames[t - 1];
    const geometry::Vertices p = prediction.frames[t] - prediction.frames[t - 1];
    for (Eigen::Index i = 0; i < d.rows(); ++i) {
      l2 += (p.row(i) - d.row(i)).norm();
      ++r.terms;
      const double nd = d.row(i).norm();
      if (nd < options.still_threshold) continue;
      const double np = p.row(i).norm();
      // atan2 of the cross and dot products stays accurate for nearly parallel vectors, where
      // acos of the normalised dot product loses half its digits.
      const double a = np > 0 ? std::atan2(d.row(i).cross(p.row(i)).norm(), d.row(i).dot(p.row(i))) : M_PI / 2;
      angle += a * kDegrees;
      ++r.counted;
    }
  }
  r.skipped = r.terms - r.counted;
  r.l2 = l2 / static_cast<double>(r.terms);
  r.direction_degrees = r.counted > 0 ? angle / static_cast<double>(r.counted) : 0.0;
  return r;
}

}  // namespace tstn::eval
