// Remeshing, edge-collapse simplification and closest-point queries: the only translation unit of
// geometry that includes CGAL's mesh-processing headers.
#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Count_stop_predicate.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/LindstromTurk.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>

#include <Eigen/Geometry>

#include <array>

#include "tstn/geometry/core/error.h"
#include "tstn/geometry/bodies/internal/cgal_mesh_ops.h"

namespace tstn::geometry::internal {
namespace {

namespace pmp = CGAL::Polygon_mesh_processing;
namespace sms = CGAL::Surface_mesh_simplification;
// Remeshing uses filtered exact predicates (Epick), as the procedural template was built with:
// the template, and so every model trained on it, depends on its decisions. Simplification and
// closest points need only plain doubles.
using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;
using Kernel = CGAL::Simple_cartesian<double>;
using Point = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;

template <typename SM = SurfaceMesh>
SM to_surface_mesh(const Mesh& mesh) {
  using P = typename SM::Point;
  std::vector<P> points;
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) points.emplace_back(mesh.V(v, 0), mesh.V(v, 1), mesh.V(v, 2));
  std::vector<std::array<std::size_t, 3>> polygons;
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    polygons.push_back({static_cast<std::size_t>(mesh.F(f, 0)), static_cast<std::size_t>(mesh.F(f, 1)),
                        static_cast<std::size_t>(mesh.F(f, 2))});
  }
  if (!pmp::is_polygon_soup_a_polygon_mesh(polygons)) {
    throw InvalidInput("the triangles do not form a manifold polygon mesh");
  }
  SM sm;
  pmp::polygon_soup_to_polygon_mesh(points, polygons, sm);
  return sm;
}

// Compacted Surface_mesh to Mesh: vertex i is CGAL's vertex index i.
template <typename SM>
Mesh from_surface_mesh(SM& sm) {
  sm.collect_garbage();
  Mesh out;
  out.V.resize(static_cast<Eigen::Index>(sm.number_of_vertices()), 3);
  for (auto v : sm.vertices()) {
    const auto& p = sm.point(v);
    out.V.row(static_cast<Eigen::Index>(v.idx())) << p.x(), p.y(), p.z();
  }
  out.F.resize(static_cast<Eigen::Index>(sm.number_of_faces()), 3);
  Eigen::Index row = 0;
  for (auto f : sm.faces()) {
    int k = 0;
    for (auto v : CGAL::vertices_around_face(sm.halfedge(f), sm)) out.F(row, k++) = static_cast<int>(v.idx());
    ++row;
  }
  return out;
}

}  // namespace

Mesh isotropic_remesh(const Mesh& mesh, double target_edge_length, int iterations) {
  auto sm = to_surface_mesh<CGAL::Surface_mesh<Epick::Point_3>>(mesh);
  pmp::isotropic_remeshing(faces(sm), target_edge_length, sm,
                           CGAL::parameters::number_of_iterations(static_cast<unsigned>(iterations)));
  return from_surface_mesh(sm);
}

Mesh decimate_edge_collapse(const Mesh& mesh, int target_vertices) {
  SurfaceMesh sm = to_surface_mesh(mesh);
  // A closed triangle mesh of V vertices has 3V - 6 edges.
  const std::size_t target_edges = static_cast<std::size_t>(std::max(12, 3 * target_vertices - 6));
  sms::Count_stop_predicate<SurfaceMesh> stop(target_edges);
  sms::edge_collapse(sm, stop,
                     CGAL::parameters::get_cost(sms::LindstromTurk_cost<SurfaceMesh>())
                         .get_placement(sms::LindstromTurk_placement<SurfaceMesh>()));
  return from_surface_mesh(sm);
}

SurfacePoints closest_surface_points(const Mesh& surface, const Vertices& points) {
  SurfaceMesh sm = to_surface_mesh(surface);
  using Primitive = CGAL::AABB_face_graph_triangle_primitive<SurfaceMesh>;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;
  Tree tree(faces(sm).first, faces(sm).second, sm);
  tree.accelerate_distance_queries();
  SurfacePoints out;
  out.faces.resize(static_cast<std::size_t>(points.rows()));
  out.weights.resize(points.rows(), 3);
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const auto [p, face] = tree.closest_point_and_primitive(Point(points(i, 0), points(i, 1), points(i, 2)));
    // Face indices are preserved by polygon_soup_to_polygon_mesh on a fresh mesh.
    const int f = static_cast<int>(face.idx());
    out.faces[static_cast<std::size_t>(i)] = f;
    const Eigen::Vector3d a = surface.V.row(surface.F(f, 0)).transpose();
    const Eigen::Vector3d b = surface.V.row(surface.F(f, 1)).transpose();
    const Eigen::Vector3d c = surface.V.row(surface.F(f, 2)).transpose();
    const Eigen::Vector3d q(p.x(), p.y(), p.z());
    // Barycentric coordinates of q in (a, b, c) by areas of the sub-triangles.
    const Eigen::Vector3d n = (b - a).cross(c - a);
    const double area = n.squaredNorm();
    double wb = area > 0 ? (q - a).cross(c - a).dot(n) / area : 0.0;
    double wc = area > 0 ? (b - a).cross(q - a).dot(n) / area : 0.0;
    wb = std::clamp(wb, 0.0, 1.0);
    wc = std::clamp(wc, 0.0, 1.0 - wb);
    out.weights.row(i) << 1.0 - wb - wc, wb, wc;
  }
  return out;
}

namespace {

using Triangle = Kernel::Triangle_3;
using TriangleIterator = std::vector<Triangle>::const_iterator;
using TrianglePrimitive = CGAL::AABB_triangle_primitive<Kernel, TriangleIterator>;
using TriangleTree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, TrianglePrimitive>>;

}  // namespace

struct GroupedClosestPoints::Trees {
  std::vector<std::vector<Triangle>> triangles;  // per group
  std::vector<std::vector<int>> faces;           // per group: mesh face of each triangle
  std::vector<std::unique_ptr<TriangleTree>> trees;
  std::vector<Eigen::AlignedBox3d> boxes;
};

GroupedClosestPoints::GroupedClosestPoints(const Mesh& surface, const std::vector<int>& face_group, int groups)
    : trees_(std::make_unique<Trees>()) {
  Trees& t = *trees_;
  t.triangles.resize(static_cast<std::size_t>(groups));
  t.faces.resize(static_cast<std::size_t>(groups));
  t.boxes.resize(static_cast<std::size_t>(groups));
  auto point = [&](int v) { return Point(surface.V(v, 0), surface.V(v, 1), surface.V(v, 2)); };
  for (Eigen::Index f = 0; f < surface.num_faces(); ++f) {
    const int g = face_group[static_cast<std::size_t>(f)];
    if (g < 0) continue;
    t.triangles[static_cast<std::size_t>(g)].emplace_back(point(surface.F(f, 0)), point(surface.F(f, 1)), point(surface.F(f, 2)));
    t.faces[static_cast<std::size_t>(g)].push_back(static_cast<int>(f));
    for (int k = 0; k < 3; ++k) t.boxes[static_cast<std::size_t>(g)].extend(surface.V.row(surface.F(f, k)).transpose());
  }
  for (auto& triangles : t.triangles) {
    if (triangles.empty()) {
      t.trees.emplace_back();
      continue;
    }
    t.trees.push_back(std::make_unique<TriangleTree>(triangles.cbegin(), triangles.cend()));
    t.trees.back()->accelerate_distance_queries();
    // The tree and its search structure are built on first use: one query now, so that concurrent
    // queries (fitting's parallel_for) only read.
    t.trees.back()->closest_point(Point(0.0, 0.0, 0.0));
  }
}

GroupedClosestPoints::~GroupedClosestPoints() = default;

bool GroupedClosestPoints::empty(int group) const { return !trees_->trees[static_cast<std::size_t>(group)]; }

double GroupedClosestPoints::box_squared_distance(int group, const Eigen::Vector3d& p) const {
  return trees_->boxes[static_cast<std::size_t>(group)].squaredExteriorDistance(p);
}

std::pair<int, Eigen::Vector3d> GroupedClosestPoints::closest(int group, const Eigen::Vector3d& p) const {
  const auto g = static_cast<std::size_t>(group);
  const auto [q, id] = trees_->trees[g]->closest_point_and_primitive(Point(p.x(), p.y(), p.z()));
  const int face = trees_->faces[g][static_cast<std::size_t>(id - trees_->triangles[g].cbegin())];
  return {face, Eigen::Vector3d(q.x(), q.y(), q.z())};
}

}  // namespace tstn::geometry::internal
