// The symmetric Hausdorff distance between two vertex sets, the paper's HDF (the reference computes
// scipy's directed_hausdorff both ways):
//   H(A, B) = max( max_a min_b ||a - b||, max_b min_a ||a - b|| )   in metres.
// Exact: a kd-tree query per point with the early exit of Taha and Hanbury (2015), which stops a
// point's search as soon as it cannot raise the maximum. Limits: vertices only; the distance between
// surfaces is surface_hausdorff.h.
#pragma once

#include "tstn/evaluation/metrics/frame_series.h"
#include "tstn/geometry/mesh/mesh.h"
#include "tstn/geometry/mesh/mesh_sequence.h"

namespace tstn::eval {

struct HausdorffResult {
  double value = 0.0;          // max of the two directed distances, metres
  double a_to_b = 0.0;         // max_a min_b ||a - b||
  double b_to_a = 0.0;         // max_b min_a ||a - b||
  Eigen::Index where_a = -1;   // the vertex of A that attains a_to_b
  Eigen::Index where_b = -1;   // the vertex of B that attains b_to_a
};

// A  #A by 3, B  #B by 3 (any sizes; no correspondence is assumed). When the sizes are equal,
// ||a_i - b_i|| is used as a free upper bound that lets most points skip their search; the result
// is exact either way. Throws tstn::InvalidInput when either set is empty or not finite.
HausdorffResult vertex_hausdorff(const geometry::Vertices& A, const geometry::Vertices& B);

// The same by brute force (#A #B distances): the oracle of the tests and the benchmark's baseline.
HausdorffResult vertex_hausdorff_brute_force(const geometry::Vertices& A, const geometry::Vertices& B);

// Per-frame vertex Hausdorff distance of two sequences of equal length, metres.
FrameSeries vertex_hausdorff(const geometry::MeshSequence& A, const geometry::MeshSequence& B);

}  // namespace tstn::eval
