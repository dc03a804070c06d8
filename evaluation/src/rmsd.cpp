#include "tstn/eval/rmsd.h"

#include <cmath>
#include <string>

#include "tstn/error.h"
#include "tstn/eval/per_vertex_error.h"

namespace tstn::eval {

double rmsd(const geometry::Vertices& A, const geometry::Vertices& B) {
  const Eigen::VectorXd d = per_vertex_error(A, B);
  if (d.size() == 0) throw InvalidInput("RMSD of empty vertex sets is undefined");
  return std::sqrt(d.squaredNorm() / static_cast<double>(d.size()));
}

SequenceRmsd rmsd(const geometry::MeshSequence& A, const geometry::MeshSequence& B) {
  if (A.num_frames() != B.num_frames() || A.num_frames() == 0) {
    throw InvalidInput("the sequences have " + std::to_string(A.num_frames()) + " and " +
                           std::to_string(B.num_frames()) + " frames",
                       {}, "compare sequences of the same non-zero length");
  }
  SequenceRmsd r;
  r.per_frame.resize(A.num_frames());
  for (Eigen::Index t = 0; t < A.num_frames(); ++t) {
    try {
      r.per_frame(t) = rmsd(A.frames[static_cast<std::size_t>(t)], B.frames[static_cast<std::size_t>(t)]);
    } catch (const InvalidInput& e) {
      ErrorLocation where = e.where();
      where.frame = t;
      throw InvalidInput(e.reason(), where, e.hint());
    }
    if (r.per_frame(t) > r.max || r.worst_frame < 0) {
      r.max = r.per_frame(t);
      r.worst_frame = t;
    }
  }
  r.mean = r.per_frame.mean();
  return r;
}

}  // namespace tstn::eval
