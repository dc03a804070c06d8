#include "tstn/evaluation/metrics/rmsd.h"

#include <cmath>

#include "tstn/evaluation/metrics/per_vertex_error.h"
#include "tstn/geometry/core/error.h"

namespace tstn::eval {

double rmsd(const geometry::Vertices& A, const geometry::Vertices& B) {
  const Eigen::VectorXd d = per_vertex_error(A, B);
  if (d.size() == 0) throw InvalidInput("RMSD of empty vertex sets is undefined");
  return std::sqrt(d.squaredNorm() / static_cast<double>(d.size()));
}

FrameSeries rmsd(const geometry::MeshSequence& A, const geometry::MeshSequence& B) {
  return per_frame(A, B, [](const geometry::Vertices& a, const geometry::Vertices& b) { return rmsd(a, b); });
}

}  // namespace tstn::eval
