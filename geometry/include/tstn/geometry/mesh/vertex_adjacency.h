// One-ring vertex adjacency of a triangle mesh: for each vertex, its edge neighbours in increasing
// order. Used for Laplacian smoothing of skin weights and for contact adjacency.
#pragma once

#include <vector>

#include "tstn/geometry/mesh/mesh.h"

namespace tstn::geometry {

// F             #F by 3 triangles
// num_vertices  #V; vertices referenced by no face get an empty list
// returns #V lists of neighbour indices, sorted, without duplicates.
std::vector<std::vector<int>> vertex_adjacency(const Faces& F, Eigen::Index num_vertices);

}  // namespace tstn::geometry
