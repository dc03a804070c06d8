// The only translation unit of geometry that includes CGAL's remeshing headers.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Surface_mesh.h>

#include <array>
#include <vector>

#include "tstn/error.h"
#include "tstn/geometry/internal/remesh.h"

namespace tstn::geometry::internal {

namespace pmp = CGAL::Polygon_mesh_processing;
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;

Mesh isotropic_remesh(const Mesh& mesh, double target_edge_length, int iterations) {
  std::vector<Point> points;
  points.reserve(static_cast<std::size_t>(mesh.V.rows()));
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) {
    points.emplace_back(mesh.V(v, 0), mesh.V(v, 1), mesh.V(v, 2));
  }
  std::vector<std::array<std::size_t, 3>> polygons;
  polygons.reserve(static_cast<std::size_t>(mesh.F.rows()));
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    polygons.push_back({static_cast<std::size_t>(mesh.F(f, 0)), static_cast<std::size_t>(mesh.F(f, 1)),
                        static_cast<std::size_t>(mesh.F(f, 2))});
  }
  if (!pmp::is_polygon_soup_a_polygon_mesh(polygons)) {
    throw InvalidInput("cannot remesh: the triangles do not form a manifold polygon mesh");
  }
  SurfaceMesh sm;
  pmp::polygon_soup_to_polygon_mesh(points, polygons, sm);
  pmp::isotropic_remeshing(faces(sm), target_edge_length, sm,
                           CGAL::parameters::number_of_iterations(static_cast<unsigned>(iterations)));
  sm.collect_garbage();

  Mesh out;
  out.V.resize(static_cast<Eigen::Index>(sm.number_of_vertices()), 3);
  for (auto v : sm.vertices()) {
    const Point& p = sm.point(v);
    out.V.row(static_cast<Eigen::Index>(v.idx())) << p.x(), p.y(), p.z();
  }
  out.F.resize(static_cast<Eigen::Index>(sm.number_of_faces()), 3);
  Eigen::Index row = 0;
  for (auto f : sm.faces()) {
    int k = 0;
    for (auto v : CGAL::vertices_around_face(sm.halfedge(f), sm)) {
      out.F(row, k++) = static_cast<int>(v.idx());
    }
    ++row;
  }
  return out;
}

}  // namespace tstn::geometry::internal
