#include <gtest/gtest.h>

#include <gif_lib.h>
#include <png.h>

#include <algorithm>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "tstn/evaluation/report/render.h"
#include "tstn/geometry/mesh/primitives.h"
#include "test_support.h"

namespace tstn::eval {
namespace {

TEST(Render, DrawsTheMeshOverTheBackground) {
  RenderOptions o;
  o.width = o.height = 64;
  const Image img = render({{geometry::make_icosphere(2), {}}}, o);
  ASSERT_EQ(img.rgb.size(), 64u * 64u * 3u);
  EXPECT_EQ(img.pixel(0, 0), Eigen::Vector3i(255, 255, 255));   // background corner
  EXPECT_NE(img.pixel(32, 32), Eigen::Vector3i(255, 255, 255));  // the sphere's middle
  // Lit from the upper left: that side is brighter than the lower right.
  EXPECT_GT(img.pixel(22, 22).sum(), img.pixel(42, 42).sum());
}

TEST(Render, PerVertexColoursShow) {
  RenderOptions o;
  o.width = o.height = 32;
  RenderItem item{geometry::make_icosphere(2), {}};
  item.colours.setZero(item.mesh.V.rows(), 3);
  item.colours.col(0).setOnes();  // pure red
  const Eigen::Vector3i p = render({item}, o).pixel(16, 16);
  EXPECT_GT(p(0), 100);
  EXPECT_EQ(p(1), 0);
  EXPECT_EQ(p(2), 0);
  item.colours.conservativeResize(5, 3);
  EXPECT_THROW(render({item}, o), InvalidInput);
}

TEST(Render, SideBySideKeepsBothInFrame) {
  RenderOptions o;
  o.width = 100;
  o.height = 50;
  const Image img = render({{geometry::make_cube(), {}}, {geometry::make_cube(), {}}}, o);
  EXPECT_NE(img.pixel(25, 25), Eigen::Vector3i(255, 255, 255));
  EXPECT_NE(img.pixel(75, 25), Eigen::Vector3i(255, 255, 255));
  EXPECT_EQ(img.pixel(50, 25), Eigen::Vector3i(255, 255, 255));  // the gap
}

// The rows of pixels that show something other than the background.
int drawn_rows(const Image& img) {
  int rows = 0;
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      if (img.pixel(x, y) != Eigen::Vector3i(255, 255, 255)) {
        ++rows;
        break;
      }
    }
  }
  return rows;
}

// The mean column of the pixels that show something other than the background.
double drawn_centre_x(const Image& img) {
  double sum = 0;
  long n = 0;
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      if (img.pixel(x, y) == Eigen::Vector3i(255, 255, 255)) continue;
      sum += x;
      ++n;
    }
  }
  return n ? sum / static_cast<double>(n) : -1.0;
}

// Issue 31, item 3: a contact sheet framed each row on its own, so a body's size changed from row
// to row. The rows now share one camera: a cube beside the row of a box three times its height
// is drawn a third as tall, where alone it would fill its image.
TEST(Render, AContactSheetStacksTheRowsThroughOneCamera) {
  RenderOptions o;
  o.width = 60;
  o.height = 40;
  geometry::Mesh tall = geometry::make_cube();
  tall.V.col(1) *= 3.0;
  const std::vector<RenderItem> first = {{geometry::make_cube(), {}}}, second = {{tall, {}}};
  const Image sheet = render_rows({first, second}, o);
  EXPECT_EQ(sheet.width, 60);
  EXPECT_EQ(sheet.height, 80);
  const std::vector<Image> rows = render_frames({first, second}, o);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_TRUE(std::equal(rows[0].rgb.begin(), rows[0].rgb.end(), sheet.rgb.begin()));
  EXPECT_TRUE(std::equal(rows[1].rgb.begin(), rows[1].rgb.end(), sheet.rgb.begin() + static_cast<long>(rows[0].rgb.size())));
  const int cube = drawn_rows(rows[0]), box = drawn_rows(rows[1]);
  EXPECT_NEAR(3.0 * cube, box, 4.0) << cube << " rows against " << box;
  EXPECT_GT(drawn_rows(render(first, o)), 2 * cube);  // alone, the cube fills its image
  EXPECT_THROW(render_rows({}, o), InvalidInput);
  EXPECT_THROW(render_frames({first, {}}, o), InvalidInput);  // frames of different item counts
}

// An animation's frames share the camera too: a cube moved right is drawn further right, where
// frames framed on their own would draw it in one place.
TEST(Render, FramesThroughOneCameraShowTheMotion) {
  RenderOptions o;
  o.width = 120;
  o.height = 40;
  geometry::Mesh moved = geometry::make_cube();
  moved.V.col(0).array() += 2.0;  // two cube widths to the right
  const std::vector<Image> frames = render_frames({{{geometry::make_cube(), {}}}, {{moved, {}}}}, o);
  const double left = drawn_centre_x(frames[0]), right = drawn_centre_x(frames[1]);
  EXPECT_GT(right - left, 30.0) << left << " " << right;
  EXPECT_NEAR(drawn_centre_x(render({{geometry::make_cube(), {}}}, o)), drawn_centre_x(render({{moved, {}}}, o)), 0.5);
  // FrameRenderer draws the same frames one at a time.
  const FrameRenderer renderer([&moved](int t) { return std::vector<RenderItem>{{t == 0 ? geometry::make_cube() : moved, {}}}; },
                               2, o);
  EXPECT_EQ(renderer.draw(1).rgb, frames[1].rgb);
  EXPECT_THROW(renderer.draw(2), std::out_of_range);
}

// The file decoded by libpng's own reader, as RGB rows.
Image decode_png(const std::filesystem::path& path) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, path.c_str())) throw std::runtime_error(png.message);
  png.format = PNG_FORMAT_RGB;
  Image img;
  img.width = static_cast<int>(png.width);
  img.height = static_cast<int>(png.height);
  img.rgb.resize(PNG_IMAGE_SIZE(png));
  if (!png_image_finish_read(&png, nullptr, img.rgb.data(), 0, nullptr)) throw std::runtime_error(png.message);
  return img;
}

TEST(Render, PngIsWrittenAtomically) {
  test::TempDir dir;
  RenderOptions o;
  o.width = 40;
  o.height = 24;  // not square, so that swapped rows and columns show
  RenderItem item{geometry::make_icosphere(2), {}};
  item.colours.setZero(item.mesh.V.rows(), 3);
  item.colours.col(2) = (item.mesh.V.col(1).array() + 1.0) / 2.0;  // blue rising with height
  const Image img = render({item}, o);
  write_png(dir / "a.png", img);
  const Image back = decode_png(dir / "a.png");
  EXPECT_EQ(back.width, 40);
  EXPECT_EQ(back.height, 24);
  EXPECT_EQ(back.rgb, img.rgb);  // every pixel, losslessly
  EXPECT_EQ(back.pixel(0, 0), Eigen::Vector3i(255, 255, 255));
  EXPECT_GT(back.pixel(20, 7)(2), back.pixel(20, 17)(2));  // the top of the sphere is bluer
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"a.png"});
  o.width = o.height = 16;
  EXPECT_THROW(write_png(dir / "no" / "b.png", render({{geometry::make_cube(), {}}}, o)), IoError);
  o.width = 4;
  EXPECT_THROW(render({{geometry::make_cube(), {}}}, o), InvalidInput);
  EXPECT_THROW(render({}, RenderOptions{}), InvalidInput);
}

// The file decoded by giflib's own reader: every frame as RGB, the delays and the loop count.
struct DecodedGif {
  std::vector<Image> frames;
  std::vector<int> delays;  // hundredths of a second
  bool loops = false;
};
DecodedGif decode_gif(const std::filesystem::path& path) {
  int error = 0;
  GifFileType* gif = DGifOpenFileName(path.c_str(), &error);
  if (!gif) throw std::runtime_error(GifErrorString(error));
  if (DGifSlurp(gif) != GIF_OK) throw std::runtime_error(GifErrorString(gif->Error));
  DecodedGif out;
  for (int k = 0; k < gif->ImageCount; ++k) {
    const SavedImage& saved = gif->SavedImages[k];
    const ColorMapObject* map = saved.ImageDesc.ColorMap ? saved.ImageDesc.ColorMap : gif->SColorMap;
    Image img;
    img.width = saved.ImageDesc.Width;
    img.height = saved.ImageDesc.Height;
    for (int p = 0; p < img.width * img.height; ++p) {
      const GifColorType c = map->Colors[saved.RasterBits[p]];
      img.rgb.insert(img.rgb.end(), {c.Red, c.Green, c.Blue});
    }
    out.frames.push_back(std::move(img));
    GraphicsControlBlock control;
    if (DGifSavedExtensionToGCB(gif, k, &control) == GIF_OK) out.delays.push_back(control.DelayTime);
    for (int e = 0; e < saved.ExtensionBlockCount; ++e) {
      const ExtensionBlock& b = saved.ExtensionBlocks[e];
      if (b.Function == APPLICATION_EXT_FUNC_CODE && b.ByteCount == 11 &&
          std::string(reinterpret_cast<const char*>(b.Bytes), 11) == "NETSCAPE2.0") {
        out.loops = true;
      }
    }
  }
  DGifCloseFile(gif, &error);
  return out;
}

// Issue 31, item 5: an animated preview. The GIF holds every frame, in order, each within a few
// levels of the rendered image (one palette of 256 colours for all), 1/fps seconds a frame, looping.
TEST(Render, AnimatedGifHoldsEveryFrame) {
  test::TempDir dir;
  RenderOptions o;
  o.width = 48;
  o.height = 32;
  std::vector<std::vector<RenderItem>> frames;
  for (int t = 0; t < 5; ++t) {
    RenderItem item{geometry::make_icosphere(2), {}};
    item.mesh.V.col(0).array() += 0.4 * t;
    item.colours.setZero(item.mesh.V.rows(), 3);
    item.colours.col(t % 3).setOnes();  // red, green, blue, red, green
    frames.push_back({item});
  }
  const std::vector<Image> images = render_frames(frames, o);
  write_gif(dir / "a.gif", 5, [&images](int t) { return images[static_cast<std::size_t>(t)]; }, 25.0);
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"a.gif"});
  const DecodedGif gif = decode_gif(dir / "a.gif");
  ASSERT_EQ(gif.frames.size(), 5u);
  EXPECT_EQ(gif.delays, std::vector<int>(5, 4));  // 100 / 25 hundredths
  EXPECT_TRUE(gif.loops);
  for (std::size_t t = 0; t < 5; ++t) {
    ASSERT_EQ(gif.frames[t].width, 48);
    ASSERT_EQ(gif.frames[t].height, 32);
    double error = 0;
    for (std::size_t p = 0; p < images[t].rgb.size(); ++p) error += std::abs(gif.frames[t].rgb[p] - images[t].rgb[p]);
    // Three shaded hues and white in 256 colours: under 1 level off on average, none on the white.
    EXPECT_LT(error / static_cast<double>(images[t].rgb.size()), 1.0) << "frame " << t;
    EXPECT_EQ(gif.frames[t].pixel(0, 0), Eigen::Vector3i(255, 255, 255)) << "frame " << t;
    EXPECT_NE(gif.frames[t].rgb, gif.frames[(t + 1) % 5].rgb);
  }
  // A frame of another size, no frames, or no frame rate: refused, and nothing is left behind.
  Image small = images[0];
  small.width = 24;
  small.rgb.resize(24u * 32u * 3u);
  EXPECT_THROW(write_gif(dir / "b.gif", 5, [&](int t) { return t == 3 ? small : images[static_cast<std::size_t>(t)]; }, 25.0),
               InvalidInput);
  EXPECT_THROW(write_gif(dir / "b.gif", 0, [&](int) { return images[0]; }, 25.0), InvalidInput);
  EXPECT_THROW(write_gif(dir / "b.gif", 1, [&](int) { return images[0]; }, 0.0), InvalidInput);
  EXPECT_THROW(write_gif(dir / "no" / "b.gif", 1, [&](int) { return images[0]; }, 25.0), IoError);
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"a.gif"});
}

// Issue 31, item 3: column labels above each slot, and a colour bar with its unit for heat maps,
// the meshes framed beside it.
TEST(Render, LabelsHeadTheSlotsAndTheColourBarShowsTheScale) {
  RenderOptions o;
  o.width = 300;
  o.height = 150;
  const std::vector<RenderItem> two = {{geometry::make_cube(), {}}, {geometry::make_cube(), {}}};
  const Image plain = render(two, o);
  o.labels = {"dt", "tstn"};
  const Image labelled = render(two, o);
  // The labels change the top band only, above each cube, and nothing below it.
  int changed_top = 0, changed_below = 0;
  for (int y = 0; y < o.height; ++y) {
    for (int x = 0; x < o.width; ++x) {
      if (plain.pixel(x, y) == labelled.pixel(x, y)) continue;
      (y < 12 ? changed_top : changed_below) += 1;
    }
  }
  EXPECT_GT(changed_top, 10);
  EXPECT_EQ(changed_below, 0);
  o.labels = {"one"};
  EXPECT_THROW(render(two, o), InvalidInput);
  o.labels.clear();
  // The bar: red at its top, blue at its bottom, at the right edge; the cubes keep clear of it.
  o.colour_bar.max = 0.05;
  o.colour_bar.unit = "m";
  const Image bar = render(two, o);
  int left = -1;  // the bar's first column
  for (int x = o.width / 2; x < o.width && left < 0; ++x) {
    const Eigen::Vector3i top = bar.pixel(x, o.height / 4 + 2), bottom = bar.pixel(x, o.height - o.height / 4 - 2);
    if (top(0) > 120 && top(2) < 30 && bottom(2) > 100 && bottom(0) < 30) left = x;  // dark red, dark blue
  }
  ASSERT_GE(left, 0) << "no column runs from red at the top to blue at the bottom";
  for (int y = 0; y < o.height; ++y) {
    for (int x = left - 3; x < left; ++x) EXPECT_EQ(bar.pixel(x, y), Eigen::Vector3i(255, 255, 255)) << x << " " << y;
  }
  EXPECT_NE(bar.rgb, plain.rgb);
}

// The frame counter's font draws inside the image and skips what falls outside.
TEST(Render, TextIsDrawnInTheImage) {
  Image img;
  img.width = 40;
  img.height = 12;
  img.rgb.assign(40u * 12u * 3u, 255);
  draw_text(img, 1, 1, "12", Eigen::Vector3i(0, 0, 0), 1);
  EXPECT_EQ(img.pixel(3, 1), Eigen::Vector3i(0, 0, 0));        // the top of the 1
  EXPECT_EQ(img.pixel(30, 6), Eigen::Vector3i(255, 255, 255));  // past the text
  draw_text(img, 35, 8, "8888", Eigen::Vector3i(0, 0, 0), 2);   // runs off the edge
  EXPECT_EQ(img.rgb.size(), 40u * 12u * 3u);
}

}  // namespace
}  // namespace tstn::eval
