// Intrinsic (edge) error, the paper's Table 2 row and L_int's per-edge term averaged:
//   E = mean_{(i,j), t} | ||v~_i^t - v~_j^t|| / ||v_i - v_j|| - 1 |        (unitless)
// over the template's edges, with v the reference (the identity mesh at rest). Edges of zero
// reference length are skipped and counted.
#pragma once

#include <cstdint>

#include "tstn/geometry/mesh/mesh.h"
#include "tstn/geometry/mesh/mesh_sequence.h"

namespace tstn::eval {

struct EdgeError {
  double mean = 0.0;              // relative, unitless (0.01 = 1 % longer or shorter)
  double max = 0.0;               // worst edge and frame
  std::int64_t terms = 0;         // edge-frame pairs averaged
  std::int64_t skipped_edges = 0; // zero-length reference edges
};

// reference  the mesh whose edge lengths are right (its faces give the edges); V  #V by 3 in the
// same vertex order. Throws tstn::InvalidInput when the vertex counts differ.
EdgeError edge_error(const geometry::Mesh& reference, const geometry::Vertices& V);
// The same over every frame of a sequence.
EdgeError edge_error(const geometry::Mesh& reference, const geometry::MeshSequence& sequence);

}  // namespace tstn::eval
