// Motion metrics of the paper's Table 1 (docs/design.md, Evaluation), over frames t >= 1 of a predicted
// sequence against the ground truth, with d_i^t = v_i^t - v_i^{t-1} a vertex's displacement:
//   L2        = mean_{i,t} || d~_i^t - d_i^t ||                      metres per frame
//   direction = mean_{i,t} angle(d~_i^t, d_i^t)                     degrees
// The angle is skipped where the ground truth barely moves (||d_i^t|| < still_threshold), and the
// count of skipped terms is reported.
#pragma once

#include <cstdint>

#include "tstn/geometry/mesh/mesh_sequence.h"

namespace tstn::eval {

struct VelocityOptions {
  double still_threshold = 1e-4;  // metres per frame (3 mm/s at 30 fps)
};

struct VelocityError {
  double l2 = 0.0;                 // metres per frame
  double direction_degrees = 0.0;  // mean over the terms counted
  std::int64_t terms = 0;          // vertex-frame pairs in the L2 mean
  std::int64_t counted = 0;        // of those, the ones in the direction mean
  std::int64_t skipped = 0;        // terms - counted: near-still ground truth
};

// truth, prediction  sequences of the same length (>= 2 frames) and vertex count. A still
// prediction against a moving truth counts as 90 degrees. Throws tstn::InvalidInput otherwise.
VelocityError velocity_error(const geometry::MeshSequence& truth, const geometry::MeshSequence& prediction,
                             const VelocityOptions& options = {});

}  // namespace tstn::eval
