#include "tstn/geometry/contacts.h"

#include <algorithm>
#include <string>

#include "tstn/error.h"
#include "tstn/geometry/closest_point_on_triangle.h"
#include "tstn/geometry/internal/cgal_mesh_ops.h"
#include "tstn/geometry/kd_tree.h"
#include "tstn/geometry/normals.h"

namespace tstn::geometry {
namespace {

void check_size(const Vertices& V, const BodyParts& parts) {
  if (V.rows() != static_cast<Eigen::Index>(parts.labels().size())) {
    throw InvalidInput("the pose has " + std::to_string(V.rows()) + " vertices, the body-part labels " +
                       std::to_string(parts.labels().size()));
  }
}

}  // namespace

BodyParts::BodyParts(std::vector<int> labels, const std::vector<int>& parents, const Faces& F)
    : labels_(std::move(labels)), faces_(F), parts_(static_cast<int>(parents.size())) {
  for (std::size_t v = 0; v < labels_.size(); ++v) {
    if (labels_[v] < 0 || labels_[v] >= parts_) {
      throw InvalidInput("vertex " + std::to_string(v) + " has body part " + std::to_string(labels_[v]) +
                         ", the skeleton has " + std::to_string(parts_) + " joints");
    }
  }
  excluded_.assign(static_cast<std::size_t>(parts_ * parts_), false);
  auto exclude = [&](int p, int q) {
    excluded_[static_cast<std::size_t>(p * parts_ + q)] = true;
    excluded_[static_cast<std::size_t>(q * parts_ + p)] = true;
  };
  for (int p = 0; p < parts_; ++p) {
    exclude(p, p);
    if (parents[static_cast<std::size_t>(p)] >= 0) exclude(p, parents[static_cast<std::size_t>(p)]);
  }
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      if (a < 0 || b < 0 || a >= static_cast<int>(labels_.size()) || b >= static_cast<int>(labels_.size())) {
        throw InvalidInput("face " + std::to_string(f) + " has a vertex outside the " +
                           std::to_string(labels_.size()) + " labelled vertices");
      }
      exclude(labels_[static_cast<std::size_t>(a)], labels_[static_cast<std::size_t>(b)]);
    }
  }
}

std::vector<Contact> find_contacts(const Vertices& V, const BodyParts& parts, double epsilon) {
  check_size(V, parts);
  const KdTree tree(V);
  std::vector<Contact> out;
  std::vector<Eigen::Index> near;
  const auto& label = parts.labels();
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    near.clear();
    tree.within(V.row(i).transpose(), epsilon, near);
    for (const Eigen::Index j : near) {
      if (j > i && parts.can_touch(label[static_cast<std::size_t>(i)], label[static_cast<std::size_t>(j)])) {
        out.push_back({i, j});
      }
    }
  }
  std::sort(out.begin(), out.end(), [](const Contact& x, const Contact& y) {
    return x.a != y.a ? x.a < y.a : x.b < y.b;
  });
  return out;
}

std::vector<Penetration> find_penetrations(const Vertices& V, const BodyParts& parts, double max_depth) {
  check_size(V, parts);
  const Vertices normals = vertex_normals(V, parts.faces());
  const auto candidates = internal::faces_near(Mesh{V, parts.faces()}, V, max_depth);
  const auto& label = parts.labels();
  const Faces& F = parts.faces();
  std::vector<Penetration> out;
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    const int p = label[static_cast<std::size_t>(i)];
    const Eigen::Vector3d v = V.row(i).transpose();
    Penetration best;
    best.depth = max_depth;
    Eigen::Vector3d weights = Eigen::Vector3d::Zero();
    for (const int f : candidates[static_cast<std::size_t>(i)]) {
      bool other = true;
      for (int k = 0; k < 3; ++k) other = other && parts.can_touch(p, label[static_cast<std::size_t>(F(f, k))]);
      if (!other) continue;
      const auto c = closest_point_on_triangle(v, V.row(F(f, 0)).transpose(), V.row(F(f, 1)).transpose(),
                                               V.row(F(f, 2)).transpose());
      const double d = (c.point - v).norm();
      if (d < best.depth) {
        best.depth = d;
        best.face = f;
        best.surface_point = c.point;
        weights = c.barycentric;
      }
    }
    if (best.face < 0) continue;
    const Eigen::Index f = best.face;
    Eigen::Vector3d n = weights(0) * normals.row(F(f, 0)).transpose() + weights(1) * normals.row(F(f, 1)).transpose() +
                        weights(2) * normals.row(F(f, 2)).transpose();
    if (n.squaredNorm() == 0.0) continue;
    n.normalize();
    if ((v - best.surface_point).dot(n) < 0.0) {
      best.vertex = i;
      best.normal = n;
      out.push_back(best);
    }
  }
  return out;
}

}  // namespace tstn::geometry
