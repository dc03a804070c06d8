#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "tstn/evaluation/report/heat_map.h"
#include "tstn/evaluation/report/plot.h"
#include "tstn/geometry/core/error.h"
#include "tstn/geometry/io/mesh_io.h"
#include "tstn/geometry/mesh/primitives.h"
#include "test_support.h"

namespace tstn::eval {
namespace {
using test::expect_error;

TEST(HeatMap, ColourScaleAndPly) {
  EXPECT_EQ(heat_colour(0.0), Eigen::RowVector3d(0, 0, 0.5));  // dark blue end
  EXPECT_GT(heat_colour(1.0)(0), 0.4);
  EXPECT_EQ(heat_colour(1.0)(2), 0.0);
  const Eigen::VectorXd values = Eigen::VectorXd::LinSpaced(12, 0.0, 0.02);
  const Colours normalised = heat_colours(values), fixed = heat_colours(values, {0.04});
  EXPECT_EQ(normalised.row(11), heat_colour(1.0));
  EXPECT_EQ(fixed.row(11), heat_colour(0.5));
  test::TempDir dir;
  const geometry::Mesh m = geometry::make_icosphere(0);
  write_heat_map_ply(dir / "heat.ply", m, values, {0.04});
  const geometry::Mesh back = geometry::read_mesh(dir / "heat.ply");
  EXPECT_EQ(back.F, m.F);
  EXPECT_LT((back.V - m.V).cwiseAbs().maxCoeff(), 1e-6);  // floats
  const std::string text = test::read_text(dir / "heat.ply");
  EXPECT_NE(text.find("property uchar red"), std::string::npos);
  EXPECT_NE(text.find("property float quality"), std::string::npos);
  expect_error<InvalidInput>([&] { write_heat_map_ply(dir / "bad.ply", m, values.head(3)); }, {"3 values"});
  EXPECT_FALSE(std::filesystem::exists(dir / "bad.ply"));
}

TEST(Plot, DrawsEverySeriesInItsColourAndRefusesNothingToDraw) {
  Series a{"a", {1, 2, 3, 4}, {0.4, 0.2, 0.1, 0.05}}, b{"b", {1, 2, 3, 4}, {0.3, 0.3, std::nan(""), 0.2}};
  PlotOptions o;
  o.width = 400;
  o.height = 300;
  o.title = "curves";
  o.log_y = true;
  const Image image = plot_series({a, b}, o);
  ASSERT_EQ(image.width, 400);
  ASSERT_EQ(image.height, 300);
  // The first two palette colours both appear (the lines and their legend swatches).
  bool blue = false, orange = false;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      blue = blue || image.pixel(x, y) == Eigen::Vector3i(31, 119, 180);
      orange = orange || image.pixel(x, y) == Eigen::Vector3i(255, 127, 14);
    }
  }
  EXPECT_TRUE(blue);
  EXPECT_TRUE(orange);
  expect_error<InvalidInput>([] { plot_series({Series{"x", {1, 2}, {1}}}); }, {"series \"x\"", "2 x and 1 y"});
  expect_error<InvalidInput>([] { plot_series({Series{"x", {1}, {std::nan("")}}}); }, {"nothing to plot"});
}

}  // namespace
}  // namespace tstn::eval
