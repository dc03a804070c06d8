// A metric evaluated frame by frame over two sequences, with its mean and worst frame: the shape
// of every per-frame result in tstn::eval.
#pragma once

#include <functional>

#include "tstn/geometry/mesh/mesh.h"
#include "tstn/geometry/mesh/mesh_sequence.h"

namespace tstn::eval {

struct FrameSeries {
  double mean = 0.0;              // mean over frames, in the metric's unit
  double max = 0.0;               // worst frame
  Eigen::Index worst_frame = -1;  // its index
  Eigen::VectorXd per_frame;      // T values
};

// Applies `metric` to frame t of A and of B for every t. Throws tstn::InvalidInput when the lengths
// differ or are 0, and rethrows the metric's InvalidInput with the frame index added.
FrameSeries per_frame(const geometry::MeshSequence& A, const geometry::MeshSequence& B,
                      const std::function<double(const geometry::Vertices&, const geometry::Vertices&)>& metric);

}  // namespace tstn::eval
