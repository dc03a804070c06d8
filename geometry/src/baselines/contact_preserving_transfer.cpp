#include "tstn/geometry/baselines/contact_preserving_transfer.h"

#include <algorithm>
#include <array>
#include <map>
#include <string>

#include "tstn/geometry/core/error.h"
#include "tstn/geometry/mesh/closest_point_on_triangle.h"
#include "deformation_transfer_system.h"

namespace tstn::geometry {
namespace {

using System = DeformationTransferSolver::System;

// One soft constraint weight * ||x_a - sum_k w_k x_{b_k} - offset||^2: vertex a held at `offset`
// from a point of the surface (a contact's partner vertex, or the closest point of the face a
// vertex penetrates). Both sides move, so two parts pressed together separate symmetrically.
struct Link {
  Eigen::Index a = 0;
  std::array<Eigen::Index, 3> b{};
  Eigen::Vector3d w = Eigen::Vector3d::Zero();
  Eigen::RowVector3d offset = Eigen::RowVector3d::Zero();
  double weight = 0.0;
};

void add_vertex(Eigen::MatrixX3d& y, Eigen::Index vertex, const Eigen::RowVector3d& value) {
  const Eigen::Index c = System::column(vertex);
  if (c >= 0) y.row(c) += value;
}

// Adds weight * L^T v for the link's difference operator L.
void scatter(Eigen::MatrixX3d& y, const Link& l, const Eigen::RowVector3d& v) {
  add_vertex(y, l.a, l.weight * v);
  for (int k = 0; k < 3; ++k) {
    if (l.w(k) != 0.0) add_vertex(y, l.b[static_cast<std::size_t>(k)], -l.weight * l.w(k) * v);
  }
}

struct Constraints {
  std::vector<Link> contacts;
  std::map<Eigen::Index, Link> penetrations;  // by vertex: the latest detection
};

Eigen::MatrixX3d right_hand_side(const Constraints& k, const Eigen::MatrixX3d& At_s) {
  Eigen::MatrixX3d b = At_s;
  for (const Link& l : k.contacts) scatter(b, l, l.offset);
  for (const auto& [v, l] : k.penetrations) scatter(b, l, l.offset);
  return b;
}

// Adds weight L^T L of one link to the triplets of the normal matrix.
void add_link(std::vector<Eigen::Triplet<double>>& t, const Link& l) {
  std::array<Eigen::Index, 4> vertex{l.a, l.b[0], l.b[1], l.b[2]};
  std::array<double, 4> coefficient{1.0, -l.w(0), -l.w(1), -l.w(2)};
  for (int r = 0; r < 4; ++r) {
    const Eigen::Index cr = System::column(vertex[static_cast<std::size_t>(r)]);
    if (cr < 0 || coefficient[static_cast<std::size_t>(r)] == 0.0) continue;
    for (int c = 0; c < 4; ++c) {
      const Eigen::Index cc = System::column(vertex[static_cast<std::size_t>(c)]);
      if (cc < 0 || coefficient[static_cast<std::size_t>(c)] == 0.0) continue;
      t.emplace_back(static_cast<int>(cr), static_cast<int>(cc),
                     l.weight * coefficient[static_cast<std::size_t>(r)] * coefficient[static_cast<std::size_t>(c)]);
    }
  }
}

// Minimises E exactly: the normal matrix with the links' terms, factorised afresh. A sparse LDLT of
// this size (the 40k unknowns of the MakeHuman body) takes about 40 ms; conjugate gradients
// preconditioned by the plain system stalled under the stiff penalties and made results worse.
Eigen::MatrixX3d solve(const System& s, const Constraints& k, const Eigen::MatrixX3d& At_s) {
  std::vector<Eigen::Triplet<double>> t;
  for (const Link& l : k.contacts) add_link(t, l);
  for (const auto& [v, l] : k.penetrations) add_link(t, l);
  Eigen::SparseMatrix<double> links(s.normal.rows(), s.normal.cols());
  links.setFromTriplets(t.begin(), t.end());
  const Eigen::SparseMatrix<double> M = s.normal + links;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(M);
  if (ldlt.info() != Eigen::Success) throw InvalidInput("the contact-preserving system could not be factorised");
  return ldlt.solve(right_hand_side(k, At_s));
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
        options.max_depth > 0 && options.rounds >= 0)) {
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
  for (const Contact& c : find_contacts(source_pose, parts_, options_.contact_epsilon)) {
    Link l;
    l.a = c.a;
    l.b = {c.b, c.b, c.b};
    l.w = Eigen::Vector3d(1, 0, 0);
    l.offset = source_pose.row(c.a) - source_pose.row(c.b);
    l.weight = options_.contact_weight;
    k.contacts.push_back(l);
  }
  out.contacts = static_cast<int>(k.contacts.size());

  // Penetrations the source itself has (skin folds at armpits and groin, self-intersecting capture)
  // are the motion's, not the transfer's: only new ones are pushed out and counted.
  std::vector<char> in_source(static_cast<std::size_t>(source_pose.rows()), 0);
  for (const auto& p : find_penetrations(source_pose, parts_, options_.max_depth)) {
    in_source[static_cast<std::size_t>(p.vertex)] = 1;
  }
  auto new_penetrations = [&](const Vertices& V) {
    auto all = find_penetrations(V, parts_, options_.max_depth);
    all.erase(std::remove_if(all.begin(), all.end(),
                             [&](const Penetration& p) { return in_source[static_cast<std::size_t>(p.vertex)] != 0; }),
              all.end());
    return all;
  };
  auto penetrations = new_penetrations(out.V);
  out.penetrations_before = static_cast<int>(penetrations.size());
  for (int round = 0; round <= options_.rounds; ++round) {
    if (penetrations.empty() && (round > 0 || k.contacts.empty())) break;
    const Faces& F = s.F;
    for (const auto& p : penetrations) {
      // Hold the vertex `margin` outside the face it went through, keeping its offset along it.
      Link l;
      l.a = p.vertex;
      l.b = {F(p.face, 0), F(p.face, 1), F(p.face, 2)};
      const auto c = closest_point_on_triangle(out.V.row(p.vertex).transpose(), out.V.row(l.b[0]).transpose(),
                                               out.V.row(l.b[1]).transpose(), out.V.row(l.b[2]).transpose());
      l.w = c.barycentric;
      const Eigen::Vector3d d = out.V.row(p.vertex).transpose() - c.point;
      l.offset = (d - d.dot(p.normal) * p.normal + options_.margin * p.normal).transpose();
      l.weight = options_.penetration_weight;
      k.penetrations[p.vertex] = l;
    }
    x = solve(s, k, At_s);
    Vertices V = s.place(x, source_pose);
    ++out.rounds;
    auto next = new_penetrations(V);
    // Deep overlaps can cascade (a pushed vertex drags the face it left into the other part); a
    // round that leaves more penetrations than the best so far is dropped, and the rounds end.
    if (round > 0 && next.size() > penetrations.size()) break;
    out.V = std::move(V);
    penetrations = std::move(next);
  }
  out.penetrations_after = static_cast<int>(penetrations.size());
  return out;
}

}  // namespace tstn::geometry
