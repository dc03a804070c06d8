// The least-squares system behind DeformationTransferSolver, shared with the contact-preserving
// baseline, which adds its own terms to the same normal equations.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include "tstn/geometry/baselines/deformation_transfer.h"

namespace tstn::geometry {

struct DeformationTransferSolver::System {
  Faces F;
  Eigen::Index n = 0;  // vertices
  Eigen::Index m = 0;  // triangles, hence fourth vertices
  // Unknown p in [0, n + m) is vertex p (p < n) or the fourth vertex of triangle p - n; vertex 0 is
  // the anchor, fixed at the origin and removed, so unknown p sits at column p - 1.
  std::vector<Eigen::Matrix3d> source_rest_inverse;  // V_j^-1 per triangle
  Eigen::SparseMatrix<double> A;                     // 3m by (n + m - 1): rows (j, column l of T_j)
  Eigen::SparseMatrix<double> At;                    // its transpose
  Eigen::SparseMatrix<double> normal;                // A^T A
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;  // of A^T A
  Eigen::RowVector3d rest_offset;                    // centroid(target rest) - centroid(source rest)
  double factorisation_seconds = 0.0;

  // The source's deformation gradients for a pose, stacked as the right-hand side targets:
  // 3m by 3, row 3j + l holds column l of S_j transposed (one coordinate per column).
  Eigen::MatrixX3d gradients(const Vertices& source_pose) const;
  // Reduced unknowns (n + m - 1 by 3) to the placed target vertices.
  Vertices place(const Eigen::MatrixX3d& x, const Vertices& source_pose) const;
  static Eigen::Index column(Eigen::Index vertex) { return vertex - 1; }  // -1 for the anchor
};

}  // namespace tstn::geometry
