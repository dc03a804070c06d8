#include <gtest/gtest.h>

#include <png.h>

#include <algorithm>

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

TEST(Render, AContactSheetStacksTheRows) {
  RenderOptions o;
  o.width = 60;
  o.height = 40;
  geometry::Mesh moved = geometry::make_cube();
  moved.V.col(1) *= 3.0;  // a tall box: its row differs from the cube's
  const std::vector<RenderItem> first = {{geometry::make_cube(), {}}}, second = {{moved, {}}};
  const Image sheet = render_rows({first, second}, o);
  EXPECT_EQ(sheet.width, 60);
  EXPECT_EQ(sheet.height, 80);
  const Image a = render(first, o), b = render(second, o);
  EXPECT_TRUE(std::equal(a.rgb.begin(), a.rgb.end(), sheet.rgb.begin()));
  EXPECT_TRUE(std::equal(b.rgb.begin(), b.rgb.end(), sheet.rgb.begin() + static_cast<long>(a.rgb.size())));
  EXPECT_NE(a.rgb, b.rgb);
  EXPECT_THROW(render_rows({}, o), InvalidInput);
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

}  // namespace
}  // namespace tstn::eval
