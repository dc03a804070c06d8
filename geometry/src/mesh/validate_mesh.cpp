#include "tstn/geometry/mesh/validate_mesh.h"

#include <Eigen/Geometry>
#include <cmath>
#include <string>

#include "tstn/geometry/core/log.h"

namespace tstn::geometry {

void validate_points(const Vertices& V, const ErrorLocation& where) {
  if (V.rows() == 0) {
    throw InvalidInput("the mesh has no vertices", where,
                       "check that the file is a mesh and not empty");
  }
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    if (!V.row(v).allFinite()) {
      throw InvalidInput("vertex " + std::to_string(v) + " has a NaN or infinite coordinate",
                         where, "repair or re-export the mesh");
    }
  }
}

MeshValidation validate_mesh(const Mesh& mesh, const ErrorLocation& where, bool warn_degenerate) {
  if (mesh.V.rows() == 0) validate_points(mesh.V, where);
  if (mesh.F.rows() == 0) {
    throw InvalidInput("the mesh has no faces (" + std::to_string(mesh.V.rows()) + " vertices)",
                       where, "tstn needs a triangle mesh, not a point cloud");
  }
  validate_points(mesh.V, where);
  const Eigen::Index n = mesh.V.rows();
  MeshValidation result;
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int i = mesh.F(f, k);
      if (i < 0 || i >= n) {
        throw InvalidInput("face " + std::to_string(f) + " uses vertex " + std::to_string(i) +
                               " but the mesh has " + std::to_string(n) + " vertices",
                           where, "face indices must lie in [0, #V)");
      }
    }
    const int a = mesh.F(f, 0), b = mesh.F(f, 1), c = mesh.F(f, 2);
    bool degenerate = a == b || b == c || a == c;
    if (!degenerate) {
      const Eigen::RowVector3d e1 = mesh.V.row(b) - mesh.V.row(a);
      const Eigen::RowVector3d e2 = mesh.V.row(c) - mesh.V.row(a);
      degenerate = e1.cross(e2).squaredNorm() == 0.0;
    }
    if (degenerate) {
      if (result.first_degenerate < 0) result.first_degenerate = f;
      ++result.degenerate_faces;
    }
  }
  if (result.degenerate_faces > 0 && warn_degenerate) {
    log::warn(internal::format_error(
        std::to_string(result.degenerate_faces) + " degenerate face(s) (repeated vertex or zero "
        "area), the first is face " + std::to_string(result.first_degenerate),
        where, "they are kept, but normals and edge ratios there are undefined"));
  }
  return result;
}

}  // namespace tstn::geometry
