#include "tstn/geometry/fitting/synthetic_scan.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "tstn/geometry/bodies/internal/cgal_mesh_ops.h"
#include "tstn/geometry/core/random.h"
#include "tstn/geometry/mesh/normals.h"

namespace tstn::geometry {
namespace {

// Uniform in [0, 1) and standard normal draws from a counter: the same scan on every machine.
struct Draws {
  std::uint64_t seed, counter = 0;
  double uniform() { return static_cast<double>(splitmix64(seed * 0x9e3779b97f4a7c15ull + ++counter) >> 11) * 0x1.0p-53; }
  double normal() {
    const double u = std::max(uniform(), 1e-300), v = uniform();
    return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * M_PI * v);
  }
};

// Drops faces whose centroid lies within a radius of one of `holes` centres (vertices drawn at
// random), the radius grown until `fraction` of the area is gone; then unused vertices.
Mesh cut_holes(const Mesh& mesh, double fraction, int holes, Draws& draws) {
  const Eigen::VectorXd area = face_areas(mesh.V, mesh.F);
  const double total = area.sum();
  std::vector<Eigen::RowVector3d> centres;
  for (int h = 0; h < holes; ++h) centres.push_back(mesh.V.row(static_cast<Eigen::Index>(draws.uniform() * static_cast<double>(mesh.V.rows()))));
  Vertices C(mesh.F.rows(), 3);
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) C.row(f) = (mesh.V.row(mesh.F(f, 0)) + mesh.V.row(mesh.F(f, 1)) + mesh.V.row(mesh.F(f, 2))) / 3.0;
  std::vector<double> nearest(static_cast<std::size_t>(mesh.F.rows()), 1e300);
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    for (const auto& c : centres) nearest[static_cast<std::size_t>(f)] = std::min(nearest[static_cast<std::size_t>(f)], (C.row(f) - c).norm());
  }
  // The radius is the distance at which the area of the nearer faces first reaches the fraction.
  std::vector<Eigen::Index> order(static_cast<std::size_t>(mesh.F.rows()));
  for (std::size_t f = 0; f < order.size(); ++f) order[f] = static_cast<Eigen::Index>(f);
  std::sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) { return nearest[static_cast<std::size_t>(a)] < nearest[static_cast<std::size_t>(b)]; });
  std::vector<char> removed(order.size(), 0);
  double cut = 0.0;
  for (Eigen::Index f : order) {
    if (cut >= fraction * total) break;
    removed[static_cast<std::size_t>(f)] = 1;
    cut += area(f);
  }
  std::vector<int> remap(static_cast<std::size_t>(mesh.V.rows()), -1);
  std::vector<Eigen::Index> kept_faces;
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    if (!removed[static_cast<std::size_t>(f)]) kept_faces.push_back(f);
  }
  Mesh out;
  out.F.resize(static_cast<Eigen::Index>(kept_faces.size()), 3);
  int next = 0;
  for (std::size_t k = 0; k < kept_faces.size(); ++k) {
    for (int c = 0; c < 3; ++c) {
      int& m = remap[static_cast<std::size_t>(mesh.F(kept_faces[k], c))];
      if (m < 0) m = next++;
      out.F(static_cast<Eigen::Index>(k), c) = m;
    }
  }
  out.V.resize(next, 3);
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) {
    if (remap[static_cast<std::size_t>(v)] >= 0) out.V.row(remap[static_cast<std::size_t>(v)]) = mesh.V.row(v);
  }
  return out;
}

}  // namespace

Scan synthetic_scan(const Mesh& truth, const SyntheticScanOptions& o) {
  Draws draws{o.seed};
  Mesh mesh = o.edge_length > 0.0 ? internal::isotropic_remesh(truth, o.edge_length, 3) : truth;
  if (o.hole_fraction > 0.0) mesh = cut_holes(mesh, o.hole_fraction, std::max(1, o.holes), draws);
  if (o.noise > 0.0) {
    const Vertices N = vertex_normals(mesh.V, mesh.F);
    for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) mesh.V.row(v) += o.noise * draws.normal() * N.row(v);
  }
  if (o.cloud_points <= 0) return make_scan(mesh, "synthetic scan");
  // Area-uniform samples: a face by its share of the area, then a uniform point in it.
  const Eigen::VectorXd area = face_areas(mesh.V, mesh.F);
  std::vector<double> cumulative(static_cast<std::size_t>(area.size()));
  double sum = 0.0;
  for (Eigen::Index f = 0; f < area.size(); ++f) cumulative[static_cast<std::size_t>(f)] = sum += area(f);
  const Vertices FN = face_normals(mesh.V, mesh.F);
  Vertices P(o.cloud_points, 3), N(o.cloud_points, 3);
  for (int i = 0; i < o.cloud_points; ++i) {
    const double pick = draws.uniform() * sum;
    const auto f = static_cast<Eigen::Index>(std::min<std::size_t>(
        static_cast<std::size_t>(std::lower_bound(cumulative.begin(), cumulative.end(), pick) - cumulative.begin()), cumulative.size() - 1));
    double a = draws.uniform(), b = draws.uniform();
    if (a + b > 1.0) {
      a = 1.0 - a;
      b = 1.0 - b;
    }
    P.row(i) = (1.0 - a - b) * mesh.V.row(mesh.F(f, 0)) + a * mesh.V.row(mesh.F(f, 1)) + b * mesh.V.row(mesh.F(f, 2));
    N.row(i) = FN.row(f);
  }
  return make_scan(P, o.cloud_normals ? N : Vertices(), "synthetic point cloud");
}

}  // namespace tstn::geometry
