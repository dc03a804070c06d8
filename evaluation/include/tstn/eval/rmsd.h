// Root-mean-square vertex distance between two meshes with the same vertex order:
//   RMSD = sqrt( (1/n) * sum_i ||v_i - w_i||^2 )   in metres.
// The paper prints (1/n)*sqrt(sum ||.||^2); its own figures (RMSD < Hausdorff) only fit the usual
// root-mean-square used here (DESIGN.md, Evaluation).
#pragma once

#include "tstn/geometry/mesh.h"
#include "tstn/geometry/mesh_sequence.h"

namespace tstn::eval {

// A, B  #V by 3 positions in corresponding order. Throws tstn::InvalidInput when the shapes differ
// or are empty.
double rmsd(const geometry::Vertices& A, const geometry::Vertices& B);

struct SequenceRmsd {
  double mean = 0.0;                // mean over frames of the per-frame RMSD, metres
  double max = 0.0;                 // worst frame, metres
  Eigen::Index worst_frame = -1;    // its index
  Eigen::VectorXd per_frame;        // T values, metres
};

// Per-frame RMSD of two sequences of equal length and vertex count.
SequenceRmsd rmsd(const geometry::MeshSequence& A, const geometry::MeshSequence& B);

}  // namespace tstn::eval
