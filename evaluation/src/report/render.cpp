#include "tstn/evaluation/report/render.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "tstn/geometry/core/error.h"
#include "tstn/geometry/mesh/bounding_box.h"
#include "tstn/geometry/mesh/normals.h"

namespace tstn::eval {

namespace {

using ItemColours = decltype(RenderItem::colours);

// The items rotated into the view and laid out left to right, with their common bounds.
struct Layout {
  std::vector<geometry::Vertices> placed;
  geometry::BoundingBox bounds;
};

Layout lay_out(const std::vector<RenderItem>& items, const RenderOptions& options) {
  const Eigen::Matrix3d view =
      (Eigen::AngleAxisd(options.pitch_degrees * M_PI / 180.0, Eigen::Vector3d::UnitX()) *
       Eigen::AngleAxisd(options.yaw_degrees * M_PI / 180.0, Eigen::Vector3d::UnitY()))
          .toRotationMatrix();
  Layout layout;
  double cursor = 0.0;
  for (std::size_t i = 0; i < items.size(); ++i) {
    const auto& item = items[i];
    if (item.colours.rows() != 0 && item.colours.rows() != item.mesh.V.rows()) {
      throw InvalidInput("render: item " + std::to_string(i) + " has " + std::to_string(item.colours.rows()) +
                         " colours for " + std::to_string(item.mesh.V.rows()) + " vertices");
    }
    geometry::Vertices V = item.mesh.V * view.transpose();
    const geometry::BoundingBox box = geometry::bounding_box(V);
    if (box.empty) throw InvalidInput("render: item " + std::to_string(i) + " has no vertices");
    V.col(0).array() += cursor - box.min.x();
    V.col(2).array() -= box.center().z();
    cursor += box.extent().x() + options.gap;
    const geometry::BoundingBox moved = geometry::bounding_box(V);
    layout.bounds.extend(moved.min);
    layout.bounds.extend(moved.max);
    layout.placed.push_back(std::move(V));
  }
  return layout;
}

// A z-buffered rasteriser with Lambert and rim shading, one triangle at a time.
class Rasteriser {
 public:
  Rasteriser(const RenderOptions& options, const geometry::BoundingBox& bounds)
      : options_(options), depth_(static_cast<std::size_t>(options.width) * options.height,
                                  -std::numeric_limits<double>::infinity()) {
    const double usable = 1.0 - 2.0 * options.margin;
    scale_ = std::min(usable * options.width / std::max(bounds.extent().x(), 1e-9),
                      usable * options.height / std::max(bounds.extent().y(), 1e-9));
    centre_ = {bounds.center().x(), bounds.center().y()};
    image_.width = options.width;
    image_.height = options.height;
    image_.rgb.resize(static_cast<std::size_t>(options.width) * options.height * 3);
    for (std::size_t p = 0; p < depth_.size(); ++p) {
      for (int c = 0; c < 3; ++c) {
        image_.rgb[p * 3 + static_cast<std::size_t>(c)] =
            static_cast<std::uint8_t>(std::lround(255.0 * std::clamp(options.background(c), 0.0, 1.0)));
      }
    }
  }

  void draw(const geometry::Vertices& V, const geometry::Faces& F, const ItemColours& colours) {
    const geometry::Vertices N = geometry::vertex_normals(V, F);
    for (Eigen::Index f = 0; f < F.rows(); ++f) draw_triangle(V, N, F, f, colours);
  }

  Image image() && { return std::move(image_); }

 private:
  Eigen::Vector3d to_screen(const Eigen::RowVector3d& p) const {
    return Eigen::Vector3d(0.5 * options_.width + (p.x() - centre_.x()) * scale_,
                           0.5 * options_.height - (p.y() - centre_.y()) * scale_, p.z());
  }

  void draw_triangle(const geometry::Vertices& V, const geometry::Vertices& N, const geometry::Faces& F, Eigen::Index f,
                     const ItemColours& colours) {
    const Eigen::Vector3d a = to_screen(V.row(F(f, 0))), b = to_screen(V.row(F(f, 1))), c = to_screen(V.row(F(f, 2)));
    const double area = (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
    if (std::abs(area) < 1e-12) return;
    const int x0 = std::max(0, static_cast<int>(std::floor(std::min({a.x(), b.x(), c.x()}))));
    const int x1 = std::min(options_.width - 1, static_cast<int>(std::ceil(std::max({a.x(), b.x(), c.x()}))));
    const int y0 = std::max(0, static_cast<int>(std::floor(std::min({a.y(), b.y(), c.y()}))));
    const int y1 = std::min(options_.height - 1, static_cast<int>(std::ceil(std::max({a.y(), b.y(), c.y()}))));
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const double px = x + 0.5, py = y + 0.5;
        const double w0 = ((b.x() - px) * (c.y() - py) - (b.y() - py) * (c.x() - px)) / area;
        const double w1 = ((c.x() - px) * (a.y() - py) - (c.y() - py) * (a.x() - px)) / area;
        const double w2 = 1.0 - w0 - w1;
        if (w0 < 0 || w1 < 0 || w2 < 0) continue;
        const double z = w0 * a.z() + w1 * b.z() + w2 * c.z();
        const std::size_t pixel = static_cast<std::size_t>(y) * options_.width + x;
        if (z <= depth_[pixel]) continue;
        depth_[pixel] = z;
        Eigen::Vector3d n = (w0 * N.row(F(f, 0)) + w1 * N.row(F(f, 1)) + w2 * N.row(F(f, 2))).transpose();
        Eigen::Vector3d base = options_.skin;
        if (colours.rows() != 0) {
          base = (w0 * colours.row(F(f, 0)) + w1 * colours.row(F(f, 1)) + w2 * colours.row(F(f, 2))).transpose();
        }
        shade(pixel, n, base);
      }
    }
  }

  void shade(std::size_t pixel, Eigen::Vector3d n, const Eigen::Vector3d& base) {
    if (n.squaredNorm() > 0) n.normalize();
    const double diffuse = std::abs(n.dot(light_));
    const double rim = std::pow(1.0 - std::abs(n.z()), 3.0);
    const Eigen::Vector3d shaded = base * (0.25 + 0.75 * diffuse) - 0.15 * rim * base;
    for (int k = 0; k < 3; ++k) {
      image_.rgb[pixel * 3 + static_cast<std::size_t>(k)] =
          static_cast<std::uint8_t>(std::lround(255.0 * std::clamp(shaded(k), 0.0, 1.0)));
    }
  }

  const RenderOptions& options_;
  double scale_ = 1.0;
  Eigen::Vector2d centre_;
  Image image_;
  std::vector<double> depth_;
  const Eigen::Vector3d light_ = Eigen::Vector3d(-0.35, 0.45, 1.0).normalized();
};

}  // namespace

Image render(const std::vector<RenderItem>& items, const RenderOptions& options) {
  if (items.empty()) throw InvalidInput("render: nothing to draw");
  if (options.width < 16 || options.height < 16 || options.width > 8192 || options.height > 8192) {
    throw InvalidInput("render: the image size must lie in [16, 8192] pixels");
  }
  const Layout layout = lay_out(items, options);
  Rasteriser rasteriser(options, layout.bounds);
  for (std::size_t i = 0; i < items.size(); ++i) rasteriser.draw(layout.placed[i], items[i].mesh.F, items[i].colours);
  return std::move(rasteriser).image();
}

Image render_rows(const std::vector<std::vector<RenderItem>>& rows, const RenderOptions& options) {
  if (rows.empty()) throw InvalidInput("render: a contact sheet needs at least one row");
  Image sheet;
  sheet.width = options.width;
  sheet.height = 0;
  for (const auto& row : rows) {
    const Image image = render(row, options);
    sheet.rgb.insert(sheet.rgb.end(), image.rgb.begin(), image.rgb.end());
    sheet.height += image.height;
  }
  return sheet;
}

}  // namespace tstn::eval
