// A small headless software rasteriser: meshes to an RGB image with Lambert shading, optional
// per-vertex colours (heat maps) and several meshes side by side. No display, GPU or VTK needed.
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

#include <Eigen/Core>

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
};

// Renders the items left to right, each centred on its own slot, with an orthographic camera.
// Throws tstn::InvalidInput for an empty item list, a colour array of the wrong size, or an image
// size outside [16, 8192].
Image render(const std::vector<RenderItem>& items, const RenderOptions& options = {});

// A contact sheet: each row of items rendered as render() does, the rows stacked top to bottom
// (width x rows * height pixels). Throws what render() throws, and tstn::InvalidInput for no rows.
Image render_rows(const std::vector<std::vector<RenderItem>>& rows, const RenderOptions& options = {});

// Writes an 8-bit RGB PNG, atomically. Throws tstn::IoError when it cannot be written.
void write_png(const std::filesystem::path& path, const Image& image);

}  // namespace tstn::eval
