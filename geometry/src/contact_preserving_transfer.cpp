#include "tstn/geometry/contact_preserving_transfer.h"

#include <map>
#include <string>

#include "tstn/error.h"
#include "tstn/geometry/internal/deformation_transfer_system.h"

namespace tstn::geometry {
namespace {

using System = DeformationTransferSolver::System;

struct Constraints {
  std::vector<Contact> contacts;
  Eigen::MatrixX3d contact_offsets;           // s_a - s_b per contact
  std::map<Eigen::Index, Eigen::RowVector3d> targets;  // penetrating vertex -> target, unplaced frame
  double wc = 0.0, wp = 0.0;
};

void add_vertex(Eigen::MatrixX3d& y, Eigen::Index vertex, const Eigen::RowVector3d& value) {
  const Eigen::Index c = System::column(vertex);
  if (c >= 0) y.row(c) += value;
}

Eigen::RowVector3d vertex_of(const Eigen::MatrixX3d& x, Eigen::Index vertex) {
  const Eigen::Index c = System::column(vertex);
  return c >= 0 ? Eigen::RowVector3d(x.row(c)) : Eigen::RowVector3d::Zero();
}

// (A^T A + contact and penetration terms) x
Eigen::MatrixX3d apply(const System& s, const Constraints& k, const Eigen::MatrixX3d& x) {
  Eigen::MatrixX3d y = s.At * (s.A * x);
  for (const Contact& c : k.contacts) {
    const Eigen::RowVector3d d = k.wc * (vertex_of(x, c.a) - vertex_of(x, c.b));
    add_vertex(y, c.a, d);
    add_vertex(y, c.b, -d);
  }
  for (const auto& [v, target] : k.targets) add_vertex(y, v, k.wp * vertex_of(x, v));
  return y;
}

Eigen::MatrixX3d right_hand_side(const System& s, const Constraints& k, const Eigen::MatrixX3d& At_s) {
  Eigen::MatrixX3d b = At_s;
  for (std::size_t i = 0; i < k.contacts.size(); ++i) {
    const Eigen::RowVector3d d = k.wc * k.contact_offsets.row(static_cast<Eigen::Index>(i));
    add_vertex(b, k.contacts[i].a, d);
    add_vertex(b, k.contacts[i].b, -d);
  }
  for (const auto& [v, target] : k.targets) add_vertex(b, v, k.wp * target);
  return b;
}

// Conjugate gradients on the three coordinate columns at once, preconditioned by the factorised
// A^T A. Returns the iterations used.
int solve(const System& s, const Constraints& k, const Eigen::MatrixX3d& b, Eigen::MatrixX3d& x,
          const ContactPreservingOptions& o) {
  Eigen::MatrixX3d r = b - apply(s, k, x);
  const Eigen::RowVector3d b_norm = b.colwise().norm().cwiseMax(1e-300);
  Eigen::MatrixX3d z = s.ldlt.solve(r);
  Eigen::MatrixX3d p = z;
  Eigen::RowVector3d rz = (r.cwiseProduct(z)).colwise().sum();
  int it = 0;
  for (; it < o.max_cg_iterations; ++it) {
    if ((r.colwise().norm().array() / b_norm.array()).maxCoeff() < o.cg_tolerance) break;
    const Eigen::MatrixX3d q = apply(s, k, p);
    const Eigen::RowVector3d pq = (p.cwiseProduct(q)).colwise().sum();
    const Eigen::RowVector3d alpha = rz.array() / pq.array().max(1e-300);
    x += p * alpha.asDiagonal();
    r -= q * alpha.asDiagonal();
    z = s.ldlt.solve(r);
    const Eigen::RowVector3d rz_next = (r.cwiseProduct(z)).colwise().sum();
    const Eigen::RowVector3d beta = rz_next.array() / rz.array().max(1e-300);
    p = z + p * beta.asDiagonal();
    rz = rz_next;
  }
  return it;
}

}  // namespace

ContactPreservingTransfer::ContactPreservingTransfer(const Mesh& source_rest, const Vertices& target_rest,
                                                     BodyParts parts, const ContactPreservingOptions& options)
    : solver_(source_rest, target_rest), parts_(std::move(parts)), options_(options) {
  if (static_cast<Eigen::Index>(parts_.labels().size()) != source_rest.num_vertices()) {
    throw InvalidInput("the body-part labels cover " + std::to_string(parts_.labels().size()) +
                       " vertices, the template has " + std::to_string(source_rest.num_vertices()));
  }
  if (!(options.contact_weight >= 0 && options.penetration_weight >= 0 && options.contact_epsilon > 0 &&
        options.max_depth > 0 && options.rounds >= 0 && options.max_cg_iterations > 0)) {
    throw InvalidInput("contact-preserving options must be non-negative weights, positive distances and counts");
  }
}

ContactPreservingTransfer::~ContactPreservingTransfer() = default;

ContactPreservingFrame ContactPreservingTransfer::transfer(const Vertices& source_pose) const {
  const System& s = solver_.system();
  ContactPreservingFrame out;
  out.V = solver_.transfer(source_pose);  // validates the pose
  const Eigen::MatrixX3d At_s = s.At * s.gradients(source_pose);
  Eigen::MatrixX3d x = s.ldlt.solve(At_s);

  Constraints k;
  k.wc = options_.contact_weight;
  k.wp = options_.penetration_weight;
  k.contacts = find_contacts(source_pose, parts_, options_.contact_epsilon);
  k.contact_offsets.resize(static_cast<Eigen::Index>(k.contacts.size()), 3);
  for (std::size_t i = 0; i < k.contacts.size(); ++i) {
    k.contact_offsets.row(static_cast<Eigen::Index>(i)) = source_pose.row(k.contacts[i].a) - source_pose.row(k.contacts[i].b);
  }
  out.contacts = static_cast<int>(k.contacts.size());

  auto penetrations = find_penetrations(out.V, parts_, options_.max_depth);
  out.penetrations_before = static_cast<int>(penetrations.size());
  for (int round = 0; round <= options_.rounds; ++round) {
    if (penetrations.empty() && (round > 0 || k.contacts.empty())) break;
    // Targets live in the solver's unplaced frame (anchor at the origin): undo the placement shift.
    const Eigen::RowVector3d shift = out.V.row(0) - vertex_of(x, 0);
    for (const auto& p : penetrations) {
      k.targets[p.vertex] = (p.surface_point + options_.margin * p.normal).transpose() - shift;
    }
    out.cg_iterations += solve(s, k, right_hand_side(s, k, At_s), x, options_);
    out.V = s.place(x, source_pose);
    ++out.rounds;
    penetrations = find_penetrations(out.V, parts_, options_.max_depth);
  }
  out.penetrations_after = static_cast<int>(penetrations.size());
  return out;
}

}  // namespace tstn::geometry
