#include <gtest/gtest.h>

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

TEST(Render, PngIsWrittenAtomically) {
  test::TempDir dir;
  RenderOptions o;
  o.width = o.height = 16;
  write_png(dir / "a.png", render({{geometry::make_cube(), {}}}, o));
  const std::string bytes = test::read_text(dir / "a.png");
  EXPECT_EQ(bytes.substr(1, 3), "PNG");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"a.png"});
  EXPECT_THROW(write_png(dir / "no" / "b.png", render({{geometry::make_cube(), {}}}, o)), IoError);
  o.width = 4;
  EXPECT_THROW(render({{geometry::make_cube(), {}}}, o), InvalidInput);
  EXPECT_THROW(render({}, RenderOptions{}), InvalidInput);
}

}  // namespace
}  // namespace tstn::eval
