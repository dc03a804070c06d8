// Contact-preserving transfer, after Basset et al. (2019), whose code is not public: deformation
// transfer plus soft constraints that keep the source's contacts and push penetrating vertices
// out. Per frame it minimises, over the target's vertices and fourth vertices x,
//   E(x) = sum_j ||T_j(x) - S_j||_F^2                                  (deformation transfer)
//        + w_c sum_{(a,b) in C} ||(x_a - x_b) - (s_a - s_b)||^2           (source contacts kept)
//        + w_p sum_{i in P} ||(x_i - sum_k c_ik x_{f_i,k}) - o_i||^2      (penetrations pushed out)
// with C the source frame's contacts (geometry/contacts.h); P the vertices of the current result
// that penetrate another part while their source vertex does not; f_i the face they went through,
// c_ik the barycentric coordinates of the closest point on it, and o_i the current offset from that
// point with its normal component replaced by +margin. Both terms are relative, so the two sides of
// a contact or a penetration move together. P is re-detected after each solve and only grows (an
// active set), for a few rounds; a round that leaves more penetrations than the one before is
// dropped and ends the rounds, because further rounds can cascade (docs/design.md, Baselines, has
// the measurements). Each solve factorises the constrained normal equations afresh (a sparse LDLT).
#pragma once

#include <memory>

#include "tstn/geometry/baselines/deformation_transfer.h"
#include "tstn/geometry/bodies/contacts.h"
#include "tstn/geometry/mesh/mesh.h"

namespace tstn::geometry {

struct ContactPreservingOptions {
  double contact_epsilon = 0.01;    // metres: source vertex pairs closer than this are contacts
  double contact_weight = 1e6;      // w_c, 1/m^2 (the gradient term is unitless)
  double penetration_weight = 1e6;  // w_p, 1/m^2
  double margin = 0.001;            // metres beyond the surface a penetrating vertex is sent
  double max_depth = 0.03;          // metres: deeper penetrations are not looked for
  int rounds = 3;                   // penetration re-detections after the first solve
};

struct ContactPreservingFrame {
  Vertices V;                  // the result, #V by 3
  int contacts = 0;            // source contacts imposed
  int penetrations_before = 0; // new ones (not in the source) in the plain deformation-transfer result
  int penetrations_after = 0;  // new ones in the result
  int rounds = 0;              // solves done
};

class ContactPreservingTransfer {
 public:
  // As DeformationTransferSolver, plus the template's body parts. Factorises once.
  ContactPreservingTransfer(const Mesh& source_rest, const Vertices& target_rest, BodyParts parts,
                            const ContactPreservingOptions& options = {});
  ~ContactPreservingTransfer();
  ContactPreservingTransfer(const ContactPreservingTransfer&) = delete;
  ContactPreservingTransfer& operator=(const ContactPreservingTransfer&) = delete;

  ContactPreservingFrame transfer(const Vertices& source_pose) const;
  const DeformationTransferSolver& deformation_transfer() const { return solver_; }
  const ContactPreservingOptions& options() const { return options_; }

 private:
  DeformationTransferSolver solver_;
  BodyParts parts_;
  ContactPreservingOptions options_;
};

}  // namespace tstn::geometry
