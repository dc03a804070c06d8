// The one translation unit of tstn::eval that includes CGAL. The kernel comes first: CGAL 5.5's
// distance.h uses CGAL::midpoint for 3D points without including its declaration.
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
// clang-format off
#include <CGAL/Polygon_mesh_processing/distance.h>
// clang-format on

#include <string>

#include "tstn/evaluation/metrics/surface_hausdorff.h"
#include "tstn/geometry/core/error.h"

namespace tstn::eval {
namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using SurfaceMesh = CGAL::Surface_mesh<Kernel::Point_3>;

SurfaceMesh to_surface_mesh(const geometry::Mesh& mesh, const char* name) {
  if (mesh.num_vertices() == 0 || mesh.num_faces() == 0) {
    throw InvalidInput(std::string("mesh ") + name + " is empty; the surface Hausdorff distance needs triangles");
  }
  if (mesh.F.minCoeff() < 0 || mesh.F.maxCoeff() >= mesh.num_vertices()) {
    throw InvalidInput(std::string("mesh ") + name + " has a face index outside its " +
                       std::to_string(mesh.num_vertices()) + " vertices");
  }
  SurfaceMesh out;
  out.reserve(static_cast<SurfaceMesh::size_type>(mesh.num_vertices()), 0,
              static_cast<SurfaceMesh::size_type>(mesh.num_faces()));
  for (Eigen::Index v = 0; v < mesh.num_vertices(); ++v) {
    out.add_vertex(Kernel::Point_3(mesh.V(v, 0), mesh.V(v, 1), mesh.V(v, 2)));
  }
  // A face the halfedge structure cannot take (a non-manifold edge) would silently shrink the
  // surface measured, so it is refused.
  std::size_t rejected = 0;
  for (Eigen::Index f = 0; f < mesh.num_faces(); ++f) {
    const auto face = out.add_face(SurfaceMesh::Vertex_index(static_cast<SurfaceMesh::size_type>(mesh.F(f, 0))),
                                   SurfaceMesh::Vertex_index(static_cast<SurfaceMesh::size_type>(mesh.F(f, 1))),
                                   SurfaceMesh::Vertex_index(static_cast<SurfaceMesh::size_type>(mesh.F(f, 2))));
    if (face == SurfaceMesh::null_face()) ++rejected;
  }
  if (rejected > 0) {
    throw InvalidInput(std::string("mesh ") + name + " has " + std::to_string(rejected) +
                           " faces that do not form a manifold surface",
                       {}, "repair the mesh (tstn info reports its topology)");
  }
  return out;
}

}  // namespace

SurfaceHausdorffResult surface_hausdorff(const geometry::Mesh& A, const geometry::Mesh& B,
                                         const SurfaceHausdorffOptions& options) {
  if (!(options.error_bound > 0.0)) {
    throw InvalidInput("the surface Hausdorff error bound must be positive, got " + std::to_string(options.error_bound));
  }
  const SurfaceMesh a = to_surface_mesh(A, "A"), b = to_surface_mesh(B, "B");
  SurfaceHausdorffResult r;
  r.value = CGAL::Polygon_mesh_processing::bounded_error_symmetric_Hausdorff_distance<CGAL::Sequential_tag>(
      a, b, options.error_bound);
  r.bound = options.error_bound;
  return r;
}

}  // namespace tstn::eval
