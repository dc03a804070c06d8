// Per-vertex error fields: the distance ||v_i - w_i|| of corresponding vertices, the raw material
// of the heat maps in the paper's Figures 3 and 4.
#pragma once

#include "tstn/geometry/mesh/mesh.h"

namespace tstn::eval {

// A, B  #V by 3 positions in corresponding order; returns #V distances in metres.
// Throws tstn::InvalidInput when the shapes differ.
Eigen::VectorXd per_vertex_error(const geometry::Vertices& A, const geometry::Vertices& B);

}  // namespace tstn::eval
