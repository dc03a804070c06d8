#include "tstn/evaluation/metrics/per_vertex_error.h"

#include <string>

#include "tstn/geometry/core/error.h"

namespace tstn::eval {

Eigen::VectorXd per_vertex_error(const geometry::Vertices& A, const geometry::Vertices& B) {
  if (A.rows() != B.rows()) {
    throw InvalidInput("the meshes have " + std::to_string(A.rows()) + " and " +
                           std::to_string(B.rows()) + " vertices",
                       {}, "corresponding-vertex metrics need the same vertex count and order");
  }
  return (A - B).rowwise().norm();
}

}  // namespace tstn::eval
