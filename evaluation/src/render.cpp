#include "tstn/eval/render.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "tstn/error.h"
#include "tstn/geometry/bounding_box.h"
#include "tstn/geometry/normals.h"

namespace tstn::eval {

Image render(const std::vector<RenderItem>& items, const RenderOptions& options) {
  if (items.empty()) throw InvalidInput("render: nothing to draw");
  if (options.width < 16 || options.height < 16 || options.width > 8192 || options.height > 8192) {
    throw InvalidInput("render: the image size must lie in [16, 8192] pixels");
  }
  const Eigen::Matrix3d view =
      (Eigen::AngleAxisd(options.pitch_degrees * M_PI / 180.0, Eigen::Vector3d::UnitX()) *
       Eigen::AngleAxisd(options.yaw_degrees * M_PI / 180.0, Eigen::Vector3d::UnitY()))
          .toRotationMatrix();

  // Rotate each mesh, then lay them out left to right.
  std::vector<geometry::Vertices> placed;
  double cursor = 0.0;
  geometry::BoundingBox all;
  for (std::size_t i = 0; i < items.size(); ++i) {
    const auto& item = items[i];
    if (item.colours.rows() != 0 && item.colours.rows() != item.mesh.V.rows()) {
      throw InvalidInput("render: item " + std::to_string(i) + " has " +
                         std::to_string(item.colours.rows()) + " colours for " +
                         std::to_string(item.mesh.V.rows()) + " vertices");
    }
    geometry::Vertices V = item.mesh.V * view.transpose();
    const geometry::BoundingBox box = geometry::bounding_box(V);
    if (box.empty) throw InvalidInput("render: item " + std::to_string(i) + " has no vertices");
    V.col(0).array() += cursor - box.min.x();
    V.col(2).array() -= box.center().z();
    cursor += box.extent().x() + options.gap;
    const geometry::BoundingBox moved = geometry::bounding_box(V);
    all.extend(moved.min);
    all.extend(moved.max);
    placed.push_back(std::move(V));
  }

  const double usable = 1.0 - 2.0 * options.margin;
  const double scale = std::min(usable * options.width / std::max(all.extent().x(), 1e-9),
                                usable * options.height / std::max(all.extent().y(), 1e-9));
  const Eigen::Vector2d centre(all.center().x(), all.center().y());
  auto to_screen = [&](const Eigen::RowVector3d& p) {
    return Eigen::Vector3d(0.5 * options.width + (p.x() - centre.x()) * scale,
                           0.5 * options.height - (p.y() - centre.y()) * scale, p.z());
  };

  Image image;
  image.width = options.width;
  image.height = options.height;
  image.rgb.resize(static_cast<std::size_t>(options.width) * options.height * 3);
  std::vector<double> depth(static_cast<std::size_t>(options.width) * options.height,
                            -std::numeric_limits<double>::infinity());
  for (std::size_t p = 0; p < depth.size(); ++p) {
    for (int c = 0; c < 3; ++c) {
      image.rgb[p * 3 + static_cast<std::size_t>(c)] =
          static_cast<std::uint8_t>(std::lround(255.0 * std::clamp(options.background(c), 0.0, 1.0)));
    }
  }
  const Eigen::Vector3d light = Eigen::Vector3d(-0.35, 0.45, 1.0).normalized();

  for (std::size_t i = 0; i < items.size(); ++i) {
    const geometry::Vertices& V = placed[i];
    const geometry::Faces& F = items[i].mesh.F;
    const geometry::Vertices N = geometry::vertex_normals(V, F);
    const auto& colours = items[i].colours;
    for (Eigen::Index f = 0; f < F.rows(); ++f) {
      const Eigen::Vector3d a = to_screen(V.row(F(f, 0))), b = to_screen(V.row(F(f, 1))),
                            c = to_screen(V.row(F(f, 2)));
      const double area = (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
      if (std::abs(area) < 1e-12) continue;
      const int x0 = std::max(0, static_cast<int>(std::floor(std::min({a.x(), b.x(), c.x()}))));
      const int x1 = std::min(options.width - 1, static_cast<int>(std::ceil(std::max({a.x(), b.x(), c.x()}))));
      const int y0 = std::max(0, static_cast<int>(std::floor(std::min({a.y(), b.y(), c.y()}))));
      const int y1 = std::min(options.height - 1, static_cast<int>(std::ceil(std::max({a.y(), b.y(), c.y()}))));
      for (int y = y0; y <= y1; ++y) {
        for (int x = x0; x <= x1; ++x) {
          const double px = x + 0.5, py = y + 0.5;
          const double w0 = ((b.x() - px) * (c.y() - py) - (b.y() - py) * (c.x() - px)) / area;
          const double w1 = ((c.x() - px) * (a.y() - py) - (c.y() - py) * (a.x() - px)) / area;
          const double w2 = 1.0 - w0 - w1;
          if (w0 < 0 || w1 < 0 || w2 < 0) continue;
          const double z = w0 * a.z() + w1 * b.z() + w2 * c.z();
          const std::size_t pixel = static_cast<std::size_t>(y) * options.width + x;
          if (z <= depth[pixel]) continue;
          depth[pixel] = z;
          Eigen::Vector3d n = (w0 * N.row(F(f, 0)) + w1 * N.row(F(f, 1)) + w2 * N.row(F(f, 2))).transpose();
          if (n.squaredNorm() > 0) n.normalize();
          const double diffuse = std::abs(n.dot(light));
          const double rim = std::pow(1.0 - std::abs(n.z()), 3.0);
          Eigen::Vector3d base = options.skin;
          if (colours.rows() != 0) {
            base = (w0 * colours.row(F(f, 0)) + w1 * colours.row(F(f, 1)) + w2 * colours.row(F(f, 2))).transpose();
          }
          const Eigen::Vector3d shaded = base * (0.25 + 0.75 * diffuse) - 0.15 * rim * base;
          for (int k = 0; k < 3; ++k) {
            image.rgb[pixel * 3 + static_cast<std::size_t>(k)] =
                static_cast<std::uint8_t>(std::lround(255.0 * std::clamp(shaded(k), 0.0, 1.0)));
          }
        }
      }
    }
  }
  return image;
}

}  // namespace tstn::eval
