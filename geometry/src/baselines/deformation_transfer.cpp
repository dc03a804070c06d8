#include "tstn/geometry/baselines/deformation_transfer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include <Eigen/Geometry>
#include <Eigen/LU>

#include "tstn/geometry/core/error.h"
#include "deformation_transfer_system.h"
#include "tstn/geometry/mesh/centroid.h"
#include "tstn/geometry/mesh/internal/union_find.h"

namespace tstn::geometry {
namespace {

// [v2 - v1, v3 - v1, v4 - v1] with Sumner and Popovic's fourth vertex. A zero-area triangle gives a
// zero third column (its gradient is then rank-deficient, never NaN).
Eigen::Matrix3d frame_of(const Vertices& V, const Faces& F, Eigen::Index j) {
  const Eigen::Vector3d v1 = V.row(F(j, 0)).transpose();
  const Eigen::Vector3d e1 = V.row(F(j, 1)).transpose() - v1, e2 = V.row(F(j, 2)).transpose() - v1;
  const Eigen::Vector3d n = e1.cross(e2);
  const double len = n.norm();
  Eigen::Matrix3d M;
  M.col(0) = e1;
  M.col(1) = e2;
  M.col(2) = len > 0 ? Eigen::Vector3d(n / std::sqrt(len)) : Eigen::Vector3d::Zero();
  return M;
}

Eigen::Matrix3d checked_inverse(const Eigen::Matrix3d& M, Eigen::Index face, const char* which) {
  const double det = M.determinant();
  // det = |n|^(3/2): a triangle of area below 1e-12 m^2 has no usable frame.
  if (!(std::abs(det) > 1e-18)) {
    throw InvalidInput(std::string("triangle ") + std::to_string(face) + " of the " + which +
                           " rest mesh has zero area; deformation transfer needs a gradient on every triangle",
                       {}, "remove degenerate triangles from the template");
  }
  return M.inverse();
}

void check_vertices(const Vertices& V, Eigen::Index n, const char* what) {
  if (V.rows() != n) {
    throw InvalidInput(std::string(what) + " has " + std::to_string(V.rows()) + " vertices, the template " +
                           std::to_string(n),
                       {}, "deformation transfer needs the template's vertex order and count");
  }
  if (!V.allFinite()) throw InvalidInput(std::string(what) + " has NaN or infinite coordinates");
}

}  // namespace

Eigen::MatrixX3d DeformationTransferSolver::System::gradients(const Vertices& source_pose) const {
  Eigen::MatrixX3d S(3 * m, 3);
  for (Eigen::Index j = 0; j < m; ++j) {
    const Eigen::Matrix3d G = frame_of(source_pose, F, j) * source_rest_inverse[static_cast<std::size_t>(j)];
    S.middleRows<3>(3 * j) = G.transpose();  // row l = column l of S_j
  }
  return S;
}

Vertices DeformationTransferSolver::System::place(const Eigen::MatrixX3d& x, const Vertices& source_pose) const {
  Vertices out(n, 3);
  out.row(0).setZero();
  out.bottomRows(n - 1) = x.topRows(n - 1);
  const Eigen::RowVector3d shift = centroid(source_pose) + rest_offset - centroid(out);
  out.rowwise() += shift;
  return out;
}

DeformationTransferSolver::DeformationTransferSolver(const Mesh& source_rest, const Vertices& target_rest)
    : system_(std::make_unique<System>()) {
  const auto start = std::chrono::steady_clock::now();
  System& s = *system_;
  s.F = source_rest.F;
  s.n = source_rest.num_vertices();
  s.m = source_rest.num_faces();
  if (s.n < 3 || s.m == 0) throw InvalidInput("deformation transfer needs a triangle mesh, the source rest mesh is empty");
  if (s.F.minCoeff() < 0 || s.F.maxCoeff() >= s.n) {
    throw InvalidInput("the source rest mesh has a face index outside its " + std::to_string(s.n) + " vertices");
  }
  check_vertices(source_rest.V, s.n, "the source rest mesh");
  {
    // One anchor fixes one translation: every vertex must be reachable from it.
    internal::UnionFind sets(static_cast<std::size_t>(s.n));
    for (Eigen::Index j = 0; j < s.m; ++j) {
      sets.unite(static_cast<std::size_t>(s.F(j, 0)), static_cast<std::size_t>(s.F(j, 1)));
      sets.unite(static_cast<std::size_t>(s.F(j, 0)), static_cast<std::size_t>(s.F(j, 2)));
    }
    for (Eigen::Index v = 1; v < s.n; ++v) {
      if (sets.find(static_cast<std::size_t>(v)) != sets.find(0)) {
        throw InvalidInput("vertex " + std::to_string(v) + " of the template is not connected to vertex 0",
                           {}, "deformation transfer needs one connected surface without unused vertices");
      }
    }
  }
  check_vertices(target_rest, s.n, "the target rest mesh");
  s.source_rest_inverse.resize(static_cast<std::size_t>(s.m));
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(static_cast<std::size_t>(12 * s.m));
  for (Eigen::Index j = 0; j < s.m; ++j) {
    s.source_rest_inverse[static_cast<std::size_t>(j)] = checked_inverse(frame_of(source_rest.V, s.F, j), j, "source");
    const Eigen::Matrix3d Winv = checked_inverse(frame_of(target_rest, s.F, j), j, "target");
    // T_j = [x2 - x1, x3 - x1, x4 - x1] Winv: column l of T_j is sum_k (x_{k+1} - x_1) Winv(k, l).
    const Eigen::Index points[4] = {s.F(j, 0), s.F(j, 1), s.F(j, 2), s.n + j};
    for (int l = 0; l < 3; ++l) {
      const Eigen::Index row = 3 * j + l;
      double first = 0.0;
      for (int k = 0; k < 3; ++k) {
        first -= Winv(k, l);
        const Eigen::Index c = System::column(points[k + 1]);
        entries.emplace_back(static_cast<int>(row), static_cast<int>(c), Winv(k, l));
      }
      const Eigen::Index c = System::column(points[0]);
      if (c >= 0) entries.emplace_back(static_cast<int>(row), static_cast<int>(c), first);
    }
  }
  // Vertex 0 is the anchor: its entries were never added, which fixes it at the origin.
  entries.erase(std::remove_if(entries.begin(), entries.end(), [](const auto& t) { return t.col() < 0; }),
                entries.end());
  s.A.resize(3 * s.m, s.n + s.m - 1);
  s.A.setFromTriplets(entries.begin(), entries.end());
  s.At = s.A.transpose();
  s.normal = s.At * s.A;
  s.ldlt.compute(s.normal);
  if (s.ldlt.info() != Eigen::Success) throw InvalidInput("the deformation-transfer system could not be factorised");
  s.rest_offset = centroid(target_rest) - centroid(source_rest.V);
  s.factorisation_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

DeformationTransferSolver::~DeformationTransferSolver() = default;

Eigen::Index DeformationTransferSolver::num_vertices() const { return system_->n; }
Eigen::Index DeformationTransferSolver::num_unknowns() const { return system_->A.cols(); }
double DeformationTransferSolver::factorisation_seconds() const { return system_->factorisation_seconds; }
const DeformationTransferSolver::System& DeformationTransferSolver::system() const { return *system_; }

Vertices DeformationTransferSolver::transfer(const Vertices& source_pose) const {
  const System& s = *system_;
  check_vertices(source_pose, s.n, "the source pose");
  const Eigen::MatrixX3d rhs = s.At * s.gradients(source_pose);
  const Eigen::MatrixX3d x = s.ldlt.solve(rhs);
  return s.place(x, source_pose);
}

}  // namespace tstn::geometry
