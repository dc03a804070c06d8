#include "tstn/geometry/mesh/normals.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace tstn::geometry {
namespace {

Eigen::RowVector3d corner(const Vertices& V, const Faces& F, Eigen::Index f, int k) {
  return V.row(F(f, k));
}

}  // namespace

Vertices face_normals(const Vertices& V, const Faces& F) {
  Vertices N(F.rows(), 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::RowVector3d n =
        (corner(V, F, f, 1) - corner(V, F, f, 0)).cross(corner(V, F, f, 2) - corner(V, F, f, 0));
    const double len = n.norm();
    N.row(f) = len > 0.0 ? Eigen::RowVector3d(n / len) : Eigen::RowVector3d::Zero();
  }
  return N;
}

Vertices vertex_normals(const Vertices& V, const Faces& F) {
  const Vertices FN = face_normals(V, F);
  Vertices N = Vertices::Zero(V.rows(), 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const Eigen::RowVector3d a = corner(V, F, f, (k + 1) % 3) - corner(V, F, f, k);
      const Eigen::RowVector3d b = corner(V, F, f, (k + 2) % 3) - corner(V, F, f, k);
      const double la = a.norm();
      const double lb = b.norm();
      if (la == 0.0 || lb == 0.0) continue;
      const double cosine = std::clamp(a.dot(b) / (la * lb), -1.0, 1.0);
      N.row(F(f, k)) += std::acos(cosine) * FN.row(f);
    }
  }
  for (Eigen::Index v = 0; v < N.rows(); ++v) {
    const double len = N.row(v).norm();
    if (len > 0.0) N.row(v) /= len;
  }
  return N;
}

Eigen::VectorXd face_areas(const Vertices& V, const Faces& F) {
  Eigen::VectorXd A(F.rows());
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    A(f) = 0.5 * (corner(V, F, f, 1) - corner(V, F, f, 0))
                     .cross(corner(V, F, f, 2) - corner(V, F, f, 0))
                     .norm();
  }
  return A;
}

}  // namespace tstn::geometry
