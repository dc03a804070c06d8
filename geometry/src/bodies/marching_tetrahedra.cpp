#include "marching_tetrahedra.h"

#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <unordered_map>
#include <vector>

#include "tstn/geometry/core/error.h"
#include "tstn/geometry/mesh/internal/union_find.h"

namespace tstn::geometry::internal {
namespace {

// Corner c of a cell is at offset (c & 1, (c >> 1) & 1, (c >> 2) & 1). The six tetrahedra share the
// diagonal 0-7 and walk along the axes, so neighbouring cells split shared faces the same way.
constexpr int kTets[6][4] = {{0, 1, 3, 7}, {0, 3, 2, 7}, {0, 2, 6, 7},
                             {0, 6, 4, 7}, {0, 4, 5, 7}, {0, 5, 1, 7}};

bool volume_sign(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& p2,
                 const Eigen::Vector3d& p3) {
  return (p1 - p0).dot((p2 - p0).cross(p3 - p0)) > 0;
}

// The grid of samples, then each cell's six tetrahedra in turn: one vertex per crossed grid edge
// (shared by the cells around it), one or two triangles per crossed tetrahedron.
class TetMesher {
 public:
  TetMesher(const std::function<double(const Eigen::Vector3d&)>& f, const Eigen::Vector3d& lo,
            const Eigen::Vector3d& hi, double spacing)
      : lo_(lo), spacing_(spacing) {
    const Eigen::Vector3d extent = hi - lo;
    nx_ = static_cast<long>(std::ceil(extent.x() / spacing)) + 1;
    ny_ = static_cast<long>(std::ceil(extent.y() / spacing)) + 1;
    nz_ = static_cast<long>(std::ceil(extent.z() / spacing)) + 1;
    values_.resize(static_cast<std::size_t>(nx_ * ny_ * nz_));
    for (long k = 0; k < nz_; ++k) {
      for (long j = 0; j < ny_; ++j) {
        for (long i = 0; i < nx_; ++i) {
          double v = f(position(i, j, k));
          if (v == 0.0) v = 1e-12;  // no vertex exactly on the surface: no zero-length edges
          values_[static_cast<std::size_t>(index(i, j, k))] = v;
        }
      }
    }
  }

  Mesh run() {
    for (long k = 0; k + 1 < nz_; ++k) {
      for (long j = 0; j + 1 < ny_; ++j) {
        for (long i = 0; i + 1 < nx_; ++i) polygonise_cell(i, j, k);
      }
    }
    Mesh mesh;
    mesh.V.resize(static_cast<Eigen::Index>(points_.size()), 3);
    for (std::size_t q = 0; q < points_.size(); ++q) mesh.V.row(static_cast<Eigen::Index>(q)) = points_[q];
    mesh.F.resize(static_cast<Eigen::Index>(triangles_.size()), 3);
    for (std::size_t q = 0; q < triangles_.size(); ++q) mesh.F.row(static_cast<Eigen::Index>(q)) = triangles_[q];
    return mesh;
  }

 private:
  long index(long i, long j, long k) const { return (k * ny_ + j) * nx_ + i; }
  Eigen::Vector3d position(long i, long j, long k) const {
    return Eigen::Vector3d(lo_.x() + i * spacing_, lo_.y() + j * spacing_, lo_.z() + k * spacing_);
  }
  double value(long id) const { return values_[static_cast<std::size_t>(id)]; }

  // The vertex where the surface crosses the grid edge between samples a and b.
  int vertex_on(long a, long b, const Eigen::Vector3d& pa, const Eigen::Vector3d& pb) {
    const uint64_t key = a < b ? (static_cast<uint64_t>(a) << 32 | static_cast<uint64_t>(b))
                               : (static_cast<uint64_t>(b) << 32 | static_cast<uint64_t>(a));
    const auto it = edge_vertex_.find(key);
    if (it != edge_vertex_.end()) return it->second;
    const double fa = value(a), fb = value(b);
    const double t = fa / (fa - fb);
    points_.push_back((pa + t * (pb - pa)).transpose());
    const int id = static_cast<int>(points_.size()) - 1;
    edge_vertex_.emplace(key, id);
    return id;
  }

  // Orientation is decided combinatorially from the sign of the tetrahedron's volume (never zero
  // on the grid), not from the triangle's normal, which is noise for a near-degenerate triangle.
  void emit(int a, int b, int c, bool flip) {
    if (flip) std::swap(b, c);
    triangles_.emplace_back(a, b, c);
  }

  void polygonise_cell(long i, long j, long k) {
    long id[8];
    bool any_in = false, any_out = false;
    for (int c = 0; c < 8; ++c) {
      id[c] = index(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1));
      (value(id[c]) < 0 ? any_in : any_out) = true;
    }
    if (!any_in || !any_out) return;
    for (const auto& tet : kTets) polygonise_tet(tet, id, i, j, k);
  }

  void polygonise_tet(const int (&tet)[4], const long (&id)[8], long i, long j, long k) {
    std::array<int, 4> in, out;
    int n_in = 0, n_out = 0;
    for (int c : tet) {
      if (value(id[c]) < 0) in[static_cast<std::size_t>(n_in++)] = c;
      else out[static_cast<std::size_t>(n_out++)] = c;
    }
    if (n_in == 0 || n_out == 0) return;
    auto p = [&](int c) { return position(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1)); };
    auto v = [&](int a, int b) { return vertex_on(id[a], id[b], p(a), p(b)); };
    // A triangle (p_ij, p_ik, p_il) around corner i faces away from i when (i, j, k, l) is
    // positively oriented; a quad likewise for (i0, i1, o0, o1).
    if (n_in == 1) {
      const bool positive = volume_sign(p(in[0]), p(out[0]), p(out[1]), p(out[2]));
      emit(v(in[0], out[0]), v(in[0], out[1]), v(in[0], out[2]), !positive);
    } else if (n_in == 3) {
      const bool positive = volume_sign(p(out[0]), p(in[0]), p(in[1]), p(in[2]));
      emit(v(out[0], in[0]), v(out[0], in[1]), v(out[0], in[2]), positive);
    } else {
      const bool positive = volume_sign(p(in[0]), p(in[1]), p(out[0]), p(out[1]));
      const int a = v(in[0], out[0]), b = v(in[0], out[1]);
      const int c = v(in[1], out[1]), d = v(in[1], out[0]);
      emit(a, b, c, !positive);
      emit(a, c, d, !positive);
    }
  }

  Eigen::Vector3d lo_;
  double spacing_;
  long nx_ = 0, ny_ = 0, nz_ = 0;
  std::vector<double> values_;
  std::vector<Eigen::RowVector3d> points_;
  std::vector<Eigen::RowVector3i> triangles_;
  std::unordered_map<uint64_t, int> edge_vertex_;
};

}  // namespace

Mesh marching_tetrahedra(const std::function<double(const Eigen::Vector3d&)>& f,
                         const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double spacing) {
  if (!(spacing > 0)) throw InvalidInput("marching tetrahedra needs a positive grid spacing");
  return TetMesher(f, lo, hi, spacing).run();
}

Mesh largest_component(const Mesh& mesh) {
  const Eigen::Index nv = mesh.V.rows();
  UnionFind sets(static_cast<std::size_t>(nv));
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    sets.unite(mesh.F(f, 0), mesh.F(f, 1));
    sets.unite(mesh.F(f, 0), mesh.F(f, 2));
  }
  std::unordered_map<std::size_t, Eigen::Index> count;
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) ++count[sets.find(mesh.F(f, 0))];
  std::size_t best = 0;
  Eigen::Index best_count = -1;
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    const std::size_t root = sets.find(mesh.F(f, 0));
    if (count[root] > best_count) {
      best_count = count[root];
      best = root;
    }
  }
  std::vector<int> remap(static_cast<std::size_t>(nv), -1);
  int kept = 0;
  for (Eigen::Index v = 0; v < nv; ++v) {
    if (sets.find(static_cast<std::size_t>(v)) == best) remap[static_cast<std::size_t>(v)] = kept++;
  }
  Mesh out;
  out.V.resize(kept, 3);
  for (Eigen::Index v = 0; v < nv; ++v) {
    if (remap[static_cast<std::size_t>(v)] >= 0) out.V.row(remap[static_cast<std::size_t>(v)]) = mesh.V.row(v);
  }
  std::vector<Eigen::RowVector3i> faces;
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    if (sets.find(mesh.F(f, 0)) != best) continue;
    faces.emplace_back(remap[mesh.F(f, 0)], remap[mesh.F(f, 1)], remap[mesh.F(f, 2)]);
  }
  out.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (std::size_t q = 0; q < faces.size(); ++q) out.F.row(static_cast<Eigen::Index>(q)) = faces[q];
  return out;
}

}  // namespace tstn::geometry::internal
