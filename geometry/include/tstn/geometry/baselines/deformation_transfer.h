// Deformation transfer (Sumner and Popovic, SIGGRAPH 2004), the same-topology case: the source's
// per-triangle deformation gradients S_j = V~_j V_j^-1, with the fourth vertex
// v4 = v1 + (v2 - v1) x (v3 - v1) / sqrt(|(v2 - v1) x (v3 - v1)|), are imposed on the target's rest
// mesh by the least-squares problem
//   min_x  sum_j || W~_j(x) W_j^-1 - S_j ||_F^2
// over the target's vertices and fourth vertices. Its normal matrix depends only on the target rest
// mesh, so it is factorised once (Eigen's sparse LDLT) and every frame is one back-substitution.
// The problem fixes shape up to a translation: the result is placed so that its centroid is the
// source frame's centroid plus the rest meshes' centroid offset.
#pragma once

#include <memory>

#include "tstn/geometry/mesh/mesh.h"

namespace tstn::geometry {

class DeformationTransferSolver {
 public:
  // source_rest  the source body at rest (#V by 3, faces F); target_rest  #V by 3, the target body
  // in the same rest pose and with the same connectivity. Factorises. Throws tstn::InvalidInput for
  // differing vertex counts, a face index out of range or a degenerate (zero-area) rest triangle,
  // which it names.
  DeformationTransferSolver(const Mesh& source_rest, const Vertices& target_rest);
  ~DeformationTransferSolver();
  DeformationTransferSolver(const DeformationTransferSolver&) = delete;
  DeformationTransferSolver& operator=(const DeformationTransferSolver&) = delete;

  Eigen::Index num_vertices() const;
  // Unknowns of the system: vertices plus one fourth vertex per triangle, less the anchor.
  Eigen::Index num_unknowns() const;
  double factorisation_seconds() const;

  // source_pose  #V by 3, the source in the frame to transfer. Returns the target in that pose.
  // Throws tstn::InvalidInput when the vertex count differs or a coordinate is not finite.
  Vertices transfer(const Vertices& source_pose) const;

  // The pieces the contact-preserving baseline builds on.
  struct System;
  const System& system() const;

 private:
  std::unique_ptr<System> system_;
};

}  // namespace tstn::geometry
