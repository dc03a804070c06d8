#include "tstn/geometry/mesh/primitives.h"

#include <cmath>
#include <map>
#include <utility>
#include <vector>

#include "tstn/geometry/core/error.h"

namespace tstn::geometry {

Mesh make_cube(double size) {
  const double h = 0.5 * size;
  Mesh m;
  m.V.resize(8, 3);
  for (int i = 0; i < 8; ++i) {
    m.V.row(i) << ((i & 1) ? h : -h), ((i & 2) ? h : -h), ((i & 4) ? h : -h);
  }
  // Two counter-clockwise triangles per side, seen from outside.
  m.F.resize(12, 3);
  m.F << 0, 2, 3, 0, 3, 1,  // z = -h
      4, 5, 7, 4, 7, 6,     // z = +h
      0, 1, 5, 0, 5, 4,     // y = -h
      2, 6, 7, 2, 7, 3,     // y = +h
      0, 4, 6, 0, 6, 2,     // x = -h
      1, 3, 7, 1, 7, 5;     // x = +h
  return m;
}

Mesh make_icosphere(int subdivisions, double radius) {
  if (subdivisions < 0 || subdivisions > 8) {
    throw InvalidInput("icosphere subdivisions must lie in [0, 8], got " +
                       std::to_string(subdivisions));
  }
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::RowVector3d> verts = {
      {-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
      {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (auto& v : verts) v.normalize();
  std::vector<Eigen::RowVector3i> faces = {
      {0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
      {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
      {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  for (int s = 0; s < subdivisions; ++s) {
    std::map<std::pair<int, int>, int> midpoint;
    auto mid = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      auto it = midpoint.find(key);
      if (it != midpoint.end()) return it->second;
      verts.push_back((0.5 * (verts[a] + verts[b])).normalized());
      const int id = static_cast<int>(verts.size()) - 1;
      midpoint.emplace(key, id);
      return id;
    };
    std::vector<Eigen::RowVector3i> next;
    next.reserve(faces.size() * 4);
    for (const auto& f : faces) {
      const int ab = mid(f[0], f[1]), bc = mid(f[1], f[2]), ca = mid(f[2], f[0]);
      next.push_back({f[0], ab, ca});
      next.push_back({f[1], bc, ab});
      next.push_back({f[2], ca, bc});
      next.push_back({ab, bc, ca});
    }
    faces = std::move(next);
  }
  Mesh m;
  m.V.resize(static_cast<Eigen::Index>(verts.size()), 3);
  for (std::size_t i = 0; i < verts.size(); ++i) m.V.row(static_cast<Eigen::Index>(i)) = radius * verts[i];
  m.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (std::size_t i = 0; i < faces.size(); ++i) m.F.row(static_cast<Eigen::Index>(i)) = faces[i];
  return m;
}

}  // namespace tstn::geometry
