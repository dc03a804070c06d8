#include "tstn/geometry/bodies/contacts.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "tstn/geometry/core/error.h"
#include "tstn/geometry/mesh/closest_point_on_triangle.h"
#include "tstn/geometry/bodies/internal/cgal_mesh_ops.h"
#include "tstn/geometry/mesh/kd_tree.h"
#include "tstn/geometry/mesh/normals.h"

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
  const auto& label = parts.labels();
  const Faces& F = parts.faces();
  // Each face belongs to the part most of its corners have (the first corner's on a three-way
  // tie), and each part gets its own AABB tree: a vertex then asks only the parts it can touch for
  // their closest point, which a tree over the whole body cannot filter (its nearest face is the
  // vertex's own). Measured on the 13,380-vertex MakeHuman body, this replaced a 1.1 s box query.
  std::vector<int> face_part(static_cast<std::size_t>(F.rows()));
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const int a = label[static_cast<std::size_t>(F(f, 0))], b = label[static_cast<std::size_t>(F(f, 1))],
              c = label[static_cast<std::size_t>(F(f, 2))];
    face_part[static_cast<std::size_t>(f)] = (b == c && a != b) ? b : a;
  }
  const internal::GroupedClosestPoints closest(Mesh{V, F}, face_part, parts.num_parts());
  const Vertices normals = vertex_normals(V, F);
  const double reach2 = max_depth * max_depth;
  std::vector<Penetration> out;
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    const int p = label[static_cast<std::size_t>(i)];
    const Eigen::Vector3d v = V.row(i).transpose();
    Penetration best;
    double best2 = reach2;
    for (int q = 0; q < parts.num_parts(); ++q) {
      if (!parts.can_touch(p, q) || closest.empty(q) || closest.box_squared_distance(q, v) >= best2) continue;
      const auto [face, point] = closest.closest(q, v);
      const double d2 = (point - v).squaredNorm();
      if (d2 < best2) {
        best2 = d2;
        best.face = face;
        best.surface_point = point;
      }
    }
    if (best.face < 0) continue;
    const Eigen::Index f = best.face;
    const auto c = closest_point_on_triangle(v, V.row(F(f, 0)).transpose(), V.row(F(f, 1)).transpose(),
                                             V.row(F(f, 2)).transpose());
    Eigen::Vector3d n = c.barycentric(0) * normals.row(F(f, 0)).transpose() +
                        c.barycentric(1) * normals.row(F(f, 1)).transpose() +
                        c.barycentric(2) * normals.row(F(f, 2)).transpose();
    if (n.squaredNorm() == 0.0) continue;
    n.normalize();
    if ((v - best.surface_point).dot(n) < 0.0) {
      best.vertex = i;
      best.depth = std::sqrt(best2);
      best.normal = n;
      out.push_back(best);
    }
  }
  return out;
}

}  // namespace tstn::geometry
