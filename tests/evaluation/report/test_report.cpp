#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <set>
#include <utility>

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

// Issue 31, item 4: ticks stood at 6.8, 12.6, 0.0749 and 0.0939. They stand at 1, 2 or 5 x 10^n.
TEST(Plot, TicksStandAtRoundValues) {
  EXPECT_EQ(axis_ticks(6.8, 12.6, false), (std::vector<double>{7, 8, 9, 10, 11, 12}));
  const std::vector<double> small = axis_ticks(0.0749, 0.0939, false);
  ASSERT_EQ(small.size(), 4u);
  for (std::size_t k = 0; k < small.size(); ++k) EXPECT_NEAR(small[k], 0.075 + 0.005 * static_cast<double>(k), 1e-12);
  EXPECT_EQ(axis_ticks(-3, 3, false), (std::vector<double>{-3, -2, -1, 0, 1, 2, 3}));
  EXPECT_EQ(axis_ticks(0, 100, false), (std::vector<double>{0, 20, 40, 60, 80, 100}));
  // Log: decades when there are three or more; 1, 2, 5 within a couple; linear within one.
  EXPECT_EQ(axis_ticks(0.003, 20, true), (std::vector<double>{0.01, 0.1, 1, 10}));
  const std::vector<double> two = axis_ticks(0.05, 3, true), expected = {0.05, 0.1, 0.2, 0.5, 1, 2};
  ASSERT_EQ(two.size(), expected.size());
  for (std::size_t k = 0; k < two.size(); ++k) EXPECT_NEAR(two[k], expected[k], 1e-12);
  EXPECT_EQ(axis_ticks(3, 7, true), (std::vector<double>{3, 4, 5, 6, 7}));
  // Every tick of any range is a round value inside it.
  for (const auto& [lo, hi] : std::vector<std::pair<double, double>>{{0.0123, 0.0456}, {-17, 230}, {1e-5, 3e-5}, {41, 43}}) {
    const std::vector<double> ticks = axis_ticks(lo, hi, false);
    EXPECT_GE(ticks.size(), 2u) << lo << " " << hi;
    EXPECT_LE(ticks.size(), 7u) << lo << " " << hi;
    for (double t : ticks) {
      EXPECT_GE(t, lo - 1e-12);
      EXPECT_LE(t, hi + 1e-12);
      const double mantissa = std::abs(t) / std::pow(10.0, std::floor(std::log10(std::abs(t) > 0 ? std::abs(t) : 1)));
      const double step = ticks.size() > 1 ? ticks[1] - ticks[0] : 1;
      const double step_mantissa = step / std::pow(10.0, std::floor(std::log10(step)));
      EXPECT_TRUE(std::abs(step_mantissa - 1) < 1e-9 || std::abs(step_mantissa - 2) < 1e-9 || std::abs(step_mantissa - 5) < 1e-9)
          << step;
      EXPECT_NEAR(std::remainder(t, step), 0.0, 1e-9 * step) << t << " " << mantissa;
    }
  }
}

// Twelve series once shared 8 colours. Each now has a colour and a dash pattern, and no two share
// both; series 0 and 10 (one colour) are told apart by the dash.
TEST(Plot, EverySeriesHasItsOwnColourAndDash) {
  std::set<std::pair<std::size_t, int>> styles;
  for (std::size_t k = 0; k < 20; ++k) styles.insert({k % 10, series_dash(k)});
  EXPECT_EQ(styles.size(), 20u);
  EXPECT_NE(series_dash(0), series_dash(10));
  // Drawn: series 0 is solid, series 1 dashed: along its flat line, series 1 leaves gaps.
  Series solid{"solid", {0, 10}, {1, 1}}, dashed{"dashed", {0, 10}, {2, 2}};
  PlotOptions o;
  o.width = 400;
  o.height = 300;
  const Image image = plot_series({solid, dashed}, o);
  // Columns right of the legend (which ends at x = 190 here) where the colour shows.
  auto coverage = [&image](const Eigen::Vector3i& colour) {
    int columns = 0;
    for (int x = 200; x < 380; ++x) {
      bool found = false;
      for (int y = 0; y < image.height && !found; ++y) found = image.pixel(x, y) == colour;
      columns += found;
    }
    return columns;
  };
  EXPECT_EQ(coverage(Eigen::Vector3i(31, 119, 180)), 180);  // solid: every column
  const int gaps = 180 - coverage(Eigen::Vector3i(255, 127, 14));
  EXPECT_GT(gaps, 30);  // dashed: 8 of every 22 pixels off, less the pen's width
  EXPECT_LT(gaps, 90);
}

}  // namespace
}  // namespace tstn::eval
