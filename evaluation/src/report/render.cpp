#include "tstn/evaluation/report/render.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

#include "canvas.h"
#include "tstn/evaluation/report/heat_map.h"
#include "tstn/geometry/core/error.h"
#include "tstn/geometry/mesh/bounding_box.h"
#include "tstn/geometry/mesh/normals.h"

namespace tstn::eval {

namespace {

using ItemColours = decltype(RenderItem::colours);

void check_items(const std::vector<RenderItem>& items, std::size_t expected, int frame) {
  if (items.size() != expected) {
    throw InvalidInput("render: frame " + std::to_string(frame) + " has " + std::to_string(items.size()) +
                       " items, frame 0 " + std::to_string(expected));
  }
  for (std::size_t i = 0; i < items.size(); ++i) {
    const auto& item = items[i];
    if (item.colours.rows() != 0 && item.colours.rows() != item.mesh.V.rows()) {
      throw InvalidInput("render: item " + std::to_string(i) + " has " + std::to_string(item.colours.rows()) +
                         " colours for " + std::to_string(item.mesh.V.rows()) + " vertices");
    }
    if (item.mesh.V.rows() == 0) throw InvalidInput("render: item " + std::to_string(i) + " has no vertices");
  }
}

void check_size(const RenderOptions& options) {
  if (options.width < 16 || options.height < 16 || options.width > 8192 || options.height > 8192) {
    throw InvalidInput("render: the image size must lie in [16, 8192] pixels");
  }
}

// The pixels the colour bar keeps at the right edge, and the font's scale.
int text_scale(const RenderOptions& options) { return std::max(1, std::min(options.width, options.height) / 300); }
int bar_space(const RenderOptions& options) {
  return options.colour_bar.max > 0 ? 16 * text_scale(options) + 6 * 9 * text_scale(options) : 0;
}

// Pixels a metre, and the screen column of the layout's middle: the bounds fill the image but
// its margins and the colour bar's space.
struct Frame {
  double scale, screen_x;
};
Frame framing(const RenderOptions& options, const geometry::BoundingBox& bounds) {
  const double usable = 1.0 - 2.0 * options.margin;
  const double width = std::max(1.0, usable * options.width - bar_space(options));
  return {std::min(width / std::max(bounds.extent().x(), 1e-9), usable * options.height / std::max(bounds.extent().y(), 1e-9)),
          0.5 * (options.width - bar_space(options))};
}

std::string bar_number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g", v);
  return buffer;
}

// The colour bar at the right edge: 0 at the bottom to max at the top, each end labelled.
void draw_colour_bar(Image& image, const RenderOptions& options) {
  const int s = text_scale(options);
  const int x0 = options.width - bar_space(options) + 4 * s, x1 = x0 + 8 * s;
  const int y0 = options.height / 4, y1 = options.height - options.height / 4;
  for (int y = y0; y <= y1; ++y) {
    const Eigen::RowVector3d c = heat_colour(static_cast<double>(y1 - y) / std::max(1, y1 - y0));
    for (int x = x0; x < x1; ++x) {
      const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(image.width) + static_cast<std::size_t>(x)) * 3;
      for (int k = 0; k < 3; ++k) image.rgb[i + static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(std::lround(255.0 * c(k)));
    }
  }
  const Eigen::Vector3i ink(40, 40, 40);
  const std::string unit = options.colour_bar.unit.empty() ? "" : " " + options.colour_bar.unit;
  draw_text(image, x1 + 2 * s, y0 - 3 * s, bar_number(options.colour_bar.max) + unit, ink, s);
  draw_text(image, x1 + 2 * s, y1 - 3 * s, "0" + unit, ink, s);
}

// A z-buffered rasteriser with Lambert and rim shading, one triangle at a time.
class Rasteriser {
 public:
  Rasteriser(const RenderOptions& options, const geometry::BoundingBox& bounds)
      : options_(options), depth_(static_cast<std::size_t>(options.width) * options.height,
                                  -std::numeric_limits<double>::infinity()) {
    const Frame frame = framing(options, bounds);
    scale_ = frame.scale;
    screen_x_ = frame.screen_x;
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
    return Eigen::Vector3d(screen_x_ + (p.x() - centre_.x()) * scale_,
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
  double screen_x_ = 0.0;
  Eigen::Vector2d centre_;
  Image image_;
  std::vector<double> depth_;
  const Eigen::Vector3d light_ = Eigen::Vector3d(-0.35, 0.45, 1.0).normalized();
};

}  // namespace

Image render(const std::vector<RenderItem>& items, const RenderOptions& options) {
  if (items.empty()) throw InvalidInput("render: nothing to draw");
  return std::move(render_frames({items}, options).front());
}

FrameRenderer::FrameRenderer(Items items, int count, const RenderOptions& options)
    : items_(std::move(items)), count_(count), options_(options) {
  if (count_ <= 0) throw InvalidInput("render: nothing to draw");
  check_size(options_);
  view_ = (Eigen::AngleAxisd(options.pitch_degrees * M_PI / 180.0, Eigen::Vector3d::UnitX()) *
           Eigen::AngleAxisd(options.yaw_degrees * M_PI / 180.0, Eigen::Vector3d::UnitY()))
              .toRotationMatrix();
  // Each item's bounds in the view over every frame give its slot, left to right.
  std::vector<geometry::BoundingBox> slots;
  for (int t = 0; t < count_; ++t) {
    const std::vector<RenderItem> frame_items = items_(t);
    if (t == 0) {
      if (frame_items.empty()) throw InvalidInput("render: nothing to draw");
      slots.resize(frame_items.size());
    }
    check_items(frame_items, slots.size(), t);
    for (std::size_t i = 0; i < frame_items.size(); ++i) {
      const geometry::BoundingBox box = geometry::bounding_box(frame_items[i].mesh.V * view_.transpose());
      slots[i].extend(box.min);
      slots[i].extend(box.max);
    }
  }
  if (!options_.labels.empty() && options_.labels.size() != slots.size()) {
    throw InvalidInput("render: " + std::to_string(options_.labels.size()) + " labels for " + std::to_string(slots.size()) +
                       " items; give one label an item");
  }
  double cursor = 0.0;
  for (const auto& slot : slots) {
    slot_centres_.push_back(cursor + 0.5 * slot.extent().x());
    shifts_.emplace_back(cursor - slot.min.x(), 0.0, -slot.center().z());
    bounds_.extend(slot.min + shifts_.back());
    bounds_.extend(slot.max + shifts_.back());
    cursor += slot.extent().x() + options.gap;
  }
}

Image FrameRenderer::draw(int frame, bool labels) const {
  if (frame < 0 || frame >= count_) throw std::out_of_range("FrameRenderer::draw: no frame " + std::to_string(frame));
  const std::vector<RenderItem> items = items_(frame);
  check_items(items, shifts_.size(), frame);
  Rasteriser rasteriser(options_, bounds_);
  for (std::size_t i = 0; i < items.size(); ++i) {
    const geometry::Vertices V = (items[i].mesh.V * view_.transpose()).rowwise() + shifts_[i];
    rasteriser.draw(V, items[i].mesh.F, items[i].colours);
  }
  Image image = std::move(rasteriser).image();
  if (labels && !options_.labels.empty()) {
    const Frame f = framing(options_, bounds_);
    const int s = text_scale(options_);
    for (std::size_t i = 0; i < options_.labels.size(); ++i) {
      const double x = f.screen_x + (slot_centres_[i] - bounds_.center().x()) * f.scale;
      const int width = 6 * s * static_cast<int>(options_.labels[i].size()) - s;
      draw_text(image, static_cast<int>(std::lround(x)) - width / 2, 2 * s, options_.labels[i], Eigen::Vector3i(40, 40, 40), s);
    }
  }
  if (options_.colour_bar.max > 0) draw_colour_bar(image, options_);
  return image;
}

std::vector<Image> render_frames(const std::vector<std::vector<RenderItem>>& frames, const RenderOptions& options) {
  if (frames.empty()) throw InvalidInput("render: nothing to draw");
  const FrameRenderer renderer([&frames](int t) { return frames[static_cast<std::size_t>(t)]; },
                               static_cast<int>(frames.size()), options);
  std::vector<Image> images;
  images.reserve(frames.size());
  for (int t = 0; t < renderer.num_frames(); ++t) images.push_back(renderer.draw(t));
  return images;
}

Image render_rows(const std::vector<std::vector<RenderItem>>& rows, const RenderOptions& options) {
  if (rows.empty()) throw InvalidInput("render: a contact sheet needs at least one row");
  Image sheet;
  sheet.width = options.width;
  sheet.height = 0;
  const FrameRenderer renderer([&rows](int t) { return rows[static_cast<std::size_t>(t)]; }, static_cast<int>(rows.size()),
                               options);
  for (int t = 0; t < renderer.num_frames(); ++t) {
    const Image image = renderer.draw(t, t == 0);  // the labels head the columns
    sheet.rgb.insert(sheet.rgb.end(), image.rgb.begin(), image.rgb.end());
    sheet.height += image.height;
  }
  return sheet;
}

void draw_text(Image& image, int x, int y, const std::string& text, const Eigen::Vector3i& colour, int scale) {
  internal::Canvas canvas{std::move(image)};
  canvas.text(x, y, text, colour, scale);
  image = std::move(canvas.image);
}

}  // namespace tstn::eval
