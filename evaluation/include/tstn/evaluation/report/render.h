// A small headless software rasteriser: meshes to an RGB image with Lambert shading, optional
// per-vertex colours (heat maps) and several meshes side by side. No display, GPU or VTK needed.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "tstn/geometry/mesh/bounding_box.h"
#include "tstn/geometry/mesh/mesh.h"

namespace tstn::eval {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  // row-major, top row first, 3 bytes a pixel

  Eigen::Vector3i pixel(int x, int y) const {
    const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) * 3;
    return {rgb[i], rgb[i + 1], rgb[i + 2]};
  }
};

struct RenderItem {
  geometry::Mesh mesh;
  // #V by 3 colours in [0, 1]; empty for the default skin tone.
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> colours;
};

struct RenderOptions {
  int width = 800;              // pixels
  int height = 800;             // pixels
  double yaw_degrees = 0.0;     // turns the meshes about +Y before viewing; 0 looks at the front (+Z)
  double pitch_degrees = 0.0;   // tilts the view down (positive) or up
  double margin = 0.05;         // fraction of the image left empty around the meshes
  double gap = 0.15;            // space between side-by-side meshes, in metres
  Eigen::Vector3d background = Eigen::Vector3d(1.0, 1.0, 1.0);
  Eigen::Vector3d skin = Eigen::Vector3d(0.86, 0.72, 0.62);
  // Drawn centred above each item's slot (a contact sheet: above its top row); empty: none, else
  // one per item.
  std::vector<std::string> labels;
  // A heat map's scale, drawn at the right edge from 0 (blue) to `max` (red), in `unit`; the items
  // are framed in the rest of the image. max <= 0: none.
  struct ColourBar {
    double max = 0.0;
    std::string unit;
  } colour_bar;
};

// Renders the items left to right, each centred on its own slot, with an orthographic camera.
// Throws tstn::InvalidInput for an empty item list, a colour array of the wrong size, labels that
// are not one an item, or an image size outside [16, 8192].
Image render(const std::vector<RenderItem>& items, const RenderOptions& options = {});

// The same items at several frames through one camera: frames[t][i] is item i at frame t. Each
// item keeps one slot, laid out from its bounds over all frames, and the framing holds every frame,
// so a body that walks moves across the image and none is re-framed or resized from frame to frame.
// Returns one width x height image a frame. Throws what render() throws, and tstn::InvalidInput for
// no frames or frames of different item counts.
std::vector<Image> render_frames(const std::vector<std::vector<RenderItem>>& frames, const RenderOptions& options = {});

// render_frames one frame at a time, for animations too long to hold: `items(t)` gives frame t's
// items, for t in [0, count). The constructor asks for every frame once to lay out the slots and
// the camera; draw(t) asks for frame t again and renders it as render_frames would. Nothing is
// held but the layout.
class FrameRenderer {
 public:
  using Items = std::function<std::vector<RenderItem>(int frame)>;
  // Throws what render_frames throws.
  FrameRenderer(Items items, int count, const RenderOptions& options = {});
  int num_frames() const { return count_; }
  // Throws std::out_of_range for a frame outside [0, num_frames()). `labels`: draw
  // RenderOptions::labels (a contact sheet draws them on its top row only).
  Image draw(int frame, bool labels = true) const;

 private:
  Items items_;
  int count_;
  RenderOptions options_;
  Eigen::Matrix3d view_;
  std::vector<Eigen::RowVector3d> shifts_;  // each item's slot
  std::vector<double> slot_centres_;        // each slot's middle, in the layout's x
  geometry::BoundingBox bounds_;
};

// A contact sheet: the rows as render_frames draws them, through one camera, stacked top to bottom
// (width x rows * height pixels), so that a body has one size in every row. Throws what
// render_frames() throws.
Image render_rows(const std::vector<std::vector<RenderItem>>& rows, const RenderOptions& options = {});

// Draws `text` with its top-left corner at (x, y) in a 5 x 7 pixel font, `scale` pixels a font
// pixel; letters the font lacks are boxes. Pixels outside the image are skipped.
void draw_text(Image& image, int x, int y, const std::string& text, const Eigen::Vector3i& colour, int scale = 2);

// Writes an 8-bit RGB PNG, atomically. Throws tstn::IoError when it cannot be written.
void write_png(const std::filesystem::path& path, const Image& image);

// Writes an animated GIF that loops, atomically: `count` frames made by `frame(t)`, all of one size,
// shown for 1 / fps seconds each (GIF counts in hundredths: at least 2, as viewers slow shorter
// delays). One palette of up to 256 colours serves every frame, chosen by median cut from up to 8
// frames spread over the animation, so colours do not flicker. `frame` is called for those
// samples, then for every frame in order; nothing is held but one frame. Throws
// tstn::InvalidInput for no frames, a frame of another size or a non-positive fps, and
// tstn::IoError when the file cannot be written.
void write_gif(const std::filesystem::path& path, int count, const std::function<Image(int)>& frame, double fps);

}  // namespace tstn::eval
