// Line plots as images, headless: training curves (losses and validation RMSD per epoch) for the
// results pages. Axes with ticks and numbers, one colour per series, a legend and a title, drawn
// with a built-in 5x7 bitmap font (letters are shown lower-case). Write the image with write_png.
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

// Throws tstn::InvalidInput when there is no finite point, a series' x and y differ in length, or
// the size is outside [200, 4096].
Image plot_series(const std::vector<Series>& series, const PlotOptions& options = {});

}  // namespace tstn::eval
