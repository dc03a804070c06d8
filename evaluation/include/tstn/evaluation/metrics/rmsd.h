// Root-mean-square vertex distance between two meshes with the same vertex order:
//   RMSD = sqrt( (1/n) * sum_i ||v_i - w_i||^2 )   in metres.
// The paper prints (1/n)*sqrt(sum ||.||^2); its own figures (RMSD < Hausdorff) only fit the usual
// root-mean-square used here (docs/design.md, Evaluation).
#pragma once

#include "tstn/evaluation/metrics/frame_series.h"
#include "tstn/geometry/mesh/mesh.h"
#include "tstn/geometry/mesh/mesh_sequence.h"

namespace tstn::eval {

// A, B  #V by 3 positions in corresponding order. Throws tstn::InvalidInput when the shapes differ
// or are empty.
double rmsd(const geometry::Vertices& A, const geometry::Vertices& B);

// Per-frame RMSD of two sequences of equal length and vertex count, metres.
FrameSeries rmsd(const geometry::MeshSequence& A, const geometry::MeshSequence& B);

}  // namespace tstn::eval
