#include "tstn/evaluation/metrics/frame_series.h"

#include <string>

#include "tstn/geometry/core/error.h"

namespace tstn::eval {

FrameSeries per_frame(const geometry::MeshSequence& A, const geometry::MeshSequence& B,
                      const std::function<double(const geometry::Vertices&, const geometry::Vertices&)>& metric) {
  if (A.num_frames() != B.num_frames() || A.num_frames() == 0) {
    throw InvalidInput("the sequences have " + std::to_string(A.num_frames()) + " and " +
                           std::to_string(B.num_frames()) + " frames",
                       {}, "compare sequences of the same non-zero length");
  }
  FrameSeries r;
  r.per_frame.resize(A.num_frames());
  for (Eigen::Index t = 0; t < A.num_frames(); ++t) {
    r.per_frame(t) = at_frame(t, [&] {
      return metric(A.frames[static_cast<std::size_t>(t)], B.frames[static_cast<std::size_t>(t)]);
    });
    if (r.per_frame(t) > r.max || r.worst_frame < 0) {
      r.max = r.per_frame(t);
      r.worst_frame = t;
    }
  }
  r.mean = r.per_frame.mean();
  return r;
}

}  // namespace tstn::eval
