// Line plots as images, headless: training curves (losses and validation RMSD per epoch) for the
// results pages. Axes with ticks at round values, a colour and a dash pattern per series (no two
// series alike up to 20), a legend and a title, drawn with a built-in 5x7 bitmap font (letters are
// shown lower-case). Write the image with write_png.
#pragma once

#include <string>
#include <vector>

#include "tstn/evaluation/report/render.h"

namespace tstn::eval {

struct Series {
  std::string name;
  std::vector<double> x, y;  // same length; non-finite points are skipped
};

struct PlotOptions {
  int width = 900;        // pixels
  int height = 540;       // pixels
  std::string title;
  std::string x_label = "epoch";
  std::string y_label;
  bool log_y = false;     // logarithmic y axis (positive values only)
};

// Tick values for an axis over [lo, hi]: multiples of 1, 2 or 5 x 10^n, the finest step that
// gives at most `most` of them inside the range (at least 2 when the range allows). On a log axis
// (lo and hi positive), the powers of ten inside, with 2 and 5 times them when there are fewer
// than three; and round linear ticks when the range spans less than a decade.
std::vector<double> axis_ticks(double lo, double hi, bool log, int most = 7);

// The dash pattern of series k (0 solid, then dashed, dotted, dash-dotted): with 10 colours, the
// pair (colour, dash) differs for every series up to 20.
int series_dash(std::size_t k);

// Throws tstn::InvalidInput when there is no finite point, a series' x and y differ in length, or
// the size is outside [200, 4096].
Image plot_series(const std::vector<Series>& series, const PlotOptions& options = {});

}  // namespace tstn::eval
