#include "tstn/evaluation/metrics/edge_error.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "tstn/geometry/core/error.h"
#include "tstn/geometry/mesh/edges.h"

namespace tstn::eval {
namespace {

struct Accumulator {
  EdgeError r;
  double sum = 0.0;
  void add(const geometry::Edges& E, const Eigen::VectorXd& rest, const geometry::Vertices& V) {
    for (Eigen::Index e = 0; e < E.rows(); ++e) {
      if (!(rest(e) > 0)) continue;
      const double term = std::abs((V.row(E(e, 0)) - V.row(E(e, 1))).norm() / rest(e) - 1.0);
      sum += term;
      r.max = std::max(r.max, term);
      ++r.terms;
    }
  }
  EdgeError finish() {
    r.mean = r.terms > 0 ? sum / static_cast<double>(r.terms) : 0.0;
    return r;
  }
};

Accumulator start(const geometry::Mesh& reference, geometry::Edges& E, Eigen::VectorXd& rest) {
  E = geometry::edges(reference.F);
  rest.resize(E.rows());
  Accumulator a;
  for (Eigen::Index e = 0; e < E.rows(); ++e) {
    rest(e) = (reference.V.row(E(e, 0)) - reference.V.row(E(e, 1))).norm();
    if (!(rest(e) > 0)) ++a.r.skipped_edges;
  }
  return a;
}

void check(const geometry::Mesh& reference, const geometry::Vertices& V) {
  if (V.rows() != reference.num_vertices()) {
    throw InvalidInput("the mesh has " + std::to_string(V.rows()) + " vertices, the reference " +
                       std::to_string(reference.num_vertices()));
  }
}

}  // namespace

EdgeError edge_error(const geometry::Mesh& reference, const geometry::Vertices& V) {
  check(reference, V);
  geometry::Edges E;
  Eigen::VectorXd rest;
  Accumulator a = start(reference, E, rest);
  a.add(E, rest, V);
  return a.finish();
}

EdgeError edge_error(const geometry::Mesh& reference, const geometry::MeshSequence& sequence) {
  geometry::Edges E;
  Eigen::VectorXd rest;
  Accumulator a = start(reference, E, rest);
  for (std::size_t t = 0; t < sequence.frames.size(); ++t) {
    at_frame(static_cast<long>(t), [&] { check(reference, sequence.frames[t]); });
    a.add(E, rest, sequence.frames[t]);
  }
  return a.finish();
}

}  // namespace tstn::eval
