// The CGAL adapter: CGAL::Surface_mesh<Point_3> in and out of tstn's core Mesh (any kernel whose
// points convert to double: Simple_cartesian<double>, Epick), a stateful transfer class for
// repeated solves and a one-shot free function in the style of Polygon Mesh Processing, and the
// per-vertex error as a Surface_mesh property map. Vertex order is preserved: core vertex i is the
// i-th live vertex of the Surface_mesh, which is vertex index i after collect_garbage().
// Header-only; link tstn::cgal.
#pragma once

#include <CGAL/Surface_mesh.h>

#include <string>
#include <vector>

#include "tstn/evaluation/metrics/per_vertex_error.h"
#include "tstn/geometry/core/error.h"
#include "tstn/methods/registry.h"
#include "tstn/methods/transfer_method.h"

namespace tstn::cgal {

// Surface_mesh -> Mesh. Throws tstn::InvalidInput naming the face when a face is not a triangle,
// and for an empty mesh. `what` names the mesh in messages.
template <typename Point>
geometry::Mesh to_mesh(const CGAL::Surface_mesh<Point>& sm, const std::string& what = "the Surface_mesh") {
  using SM = CGAL::Surface_mesh<Point>;
  if (sm.number_of_vertices() == 0) throw InvalidInput(what + " has no vertices");
  geometry::Mesh out;
  out.V.resize(static_cast<Eigen::Index>(sm.number_of_vertices()), 3);
  std::vector<int> index(sm.num_vertices(), -1);  // CGAL index (with garbage) -> core index
  int next = 0;
  for (typename SM::Vertex_index v : sm.vertices()) {
    const Point& p = sm.point(v);
    out.V.row(next) << CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z());
    index[static_cast<std::size_t>(v)] = next++;
  }
  out.F.resize(static_cast<Eigen::Index>(sm.number_of_faces()), 3);
  Eigen::Index f = 0;
  for (typename SM::Face_index face : sm.faces()) {
    int k = 0;
    for (typename SM::Vertex_index v : CGAL::vertices_around_face(sm.halfedge(face), sm)) {
      if (k < 3) out.F(f, k) = index[static_cast<std::size_t>(v)];
      ++k;
    }
    if (k != 3) {
      throw InvalidInput(what + ": face " + std::to_string(static_cast<std::size_t>(face)) + " has " + std::to_string(k) +
                             " vertices; tstn takes triangle meshes",
                         {}, "triangulate it first (CGAL::Polygon_mesh_processing::triangulate_faces)");
    }
    ++f;
  }
  return out;
}

// Mesh -> a fresh Surface_mesh, vertex i at index i. Throws tstn::InvalidInput when a face cannot
// be added (a non-manifold configuration), naming it.
template <typename Point>
CGAL::Surface_mesh<Point> to_surface_mesh(const geometry::Mesh& mesh) {
  using SM = CGAL::Surface_mesh<Point>;
  SM sm;
  sm.reserve(static_cast<typename SM::size_type>(mesh.num_vertices()), 0,
             static_cast<typename SM::size_type>(mesh.num_faces()));
  for (Eigen::Index v = 0; v < mesh.num_vertices(); ++v) sm.add_vertex(Point(mesh.V(v, 0), mesh.V(v, 1), mesh.V(v, 2)));
  for (Eigen::Index f = 0; f < mesh.num_faces(); ++f) {
    auto vi = [&](int k) { return typename SM::Vertex_index(static_cast<typename SM::size_type>(mesh.F(f, k))); };
    if (sm.add_face(vi(0), vi(1), vi(2)) == SM::null_face()) {
      throw InvalidInput("face " + std::to_string(f) + " cannot be added to a Surface_mesh (non-manifold)");
    }
  }
  return sm;
}

// The same geometry with new positions: a copy of `like` whose i-th live vertex moves to V.row(i).
template <typename Point>
CGAL::Surface_mesh<Point> with_positions(const CGAL::Surface_mesh<Point>& like, const geometry::Vertices& V) {
  if (static_cast<Eigen::Index>(like.number_of_vertices()) != V.rows()) {
    throw InvalidInput("the Surface_mesh has " + std::to_string(like.number_of_vertices()) + " vertices, the result " +
                       std::to_string(V.rows()));
  }
  CGAL::Surface_mesh<Point> out = like;
  Eigen::Index i = 0;
  for (auto v : out.vertices()) {
    out.point(v) = Point(V(i, 0), V(i, 1), V(i, 2));
    ++i;
  }
  return out;
}

// The per-vertex distance between corresponding vertices of `mesh` and `truth` (metres), stored in
// the vertex property map `name` of `mesh` (created or overwritten) and returned.
template <typename Point>
typename CGAL::Surface_mesh<Point>::template Property_map<typename CGAL::Surface_mesh<Point>::Vertex_index, double>
add_per_vertex_error(CGAL::Surface_mesh<Point>& mesh, const CGAL::Surface_mesh<Point>& truth,
                     const std::string& name = "v:tstn_error") {
  using SM = CGAL::Surface_mesh<Point>;
  const Eigen::VectorXd e = eval::per_vertex_error(to_mesh(mesh, "the mesh").V, to_mesh(truth, "the truth").V);
  auto [map, created] = mesh.template add_property_map<typename SM::Vertex_index, double>(name, 0.0);
  (void)created;
  Eigen::Index i = 0;
  for (auto v : mesh.vertices()) map[v] = e(i++);
  return map;
}

// The stateful form, for repeated solves: create once (a model is loaded, a system factorised at
// the first transfer for an identity), then transfer many sequences.
template <typename Point>
class SurfaceMeshTransfer {
 public:
  using SurfaceMesh = CGAL::Surface_mesh<Point>;

  // method  a registry name ("tstn", "npt", "dt", "cpst") or "name:model-file".
  explicit SurfaceMeshTransfer(const std::string& method, const MethodOptions& options = {})
      : method_(create_method_from_spec(method, options)) {}

  void set_source_rest(const SurfaceMesh& rest) { method_->set_source_rest(to_mesh(rest, "the source rest mesh")); }
  void prepare() { method_->prepare(); }

  // The identity performing the motion; each output frame is a copy of the identity's
  // Surface_mesh (same vertex and face indices, property maps included) with new positions.
  std::vector<SurfaceMesh> transfer(const SurfaceMesh& identity, const std::vector<SurfaceMesh>& motion) {
    geometry::MeshSequence seq;
    for (std::size_t t = 0; t < motion.size(); ++t) {
      geometry::Mesh frame = to_mesh(motion[t], "motion frame " + std::to_string(t));
      if (t == 0) seq.F = frame.F;
      seq.frames.push_back(std::move(frame.V));
    }
    const TransferResult result = method_->transfer(to_mesh(identity, "the identity"), seq);
    timings_ = result.timings;
    std::vector<SurfaceMesh> out;
    out.reserve(result.sequence.frames.size());
    for (const auto& V : result.sequence.frames) out.push_back(with_positions(identity, V));
    return out;
  }

  const TransferTimings& timings() const { return timings_; }
  TransferMethod& method() { return *method_; }

 private:
  TransferMethod::Ptr method_;
  TransferTimings timings_;
};

// One-shot form: transfer_shape(identity, motion, "dt", options, &source_rest).
template <typename Point>
std::vector<CGAL::Surface_mesh<Point>> transfer_shape(const CGAL::Surface_mesh<Point>& identity,
                                                      const std::vector<CGAL::Surface_mesh<Point>>& motion,
                                                      const std::string& method = "tstn",
                                                      const MethodOptions& options = {},
                                                      const CGAL::Surface_mesh<Point>* source_rest = nullptr) {
  SurfaceMeshTransfer<Point> transfer(method, options);
  if (source_rest) transfer.set_source_rest(*source_rest);
  return transfer.transfer(identity, motion);
}

}  // namespace tstn::cgal
