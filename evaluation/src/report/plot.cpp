#include "tstn/evaluation/report/plot.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>

#include "canvas.h"
#include "tstn/geometry/core/error.h"

namespace tstn::eval {
namespace {

using internal::Canvas;

std::string number(double v) {
  char buffer[32];
  if (v != 0 && (std::abs(v) >= 1e5 || std::abs(v) < 1e-3)) {
    std::snprintf(buffer, sizeof buffer, "%.1e", v);
  } else {
    std::snprintf(buffer, sizeof buffer, "%.3g", v);
  }
  return buffer;
}

const Eigen::Vector3i kPalette[] = {{31, 119, 180}, {255, 127, 14}, {44, 160, 44}, {214, 39, 40},
                                    {148, 103, 189}, {140, 86, 75}, {227, 119, 194}, {127, 127, 127},
                                    {188, 189, 34}, {23, 190, 207}};

// Draws a polyline segment with a dash pattern, continuing the pattern from `travelled` pixels.
void dashed(Canvas& c, double x0, double y0, double x1, double y1, const Eigen::Vector3i& colour, int dash,
            double& travelled) {
  // On and off lengths in pixels: solid, dashed, dotted, dash-dotted.
  static const std::vector<std::vector<double>> kPatterns = {{1, 0}, {14, 8}, {3, 5}, {14, 5, 3, 5}};
  const std::vector<double>& pattern = kPatterns[static_cast<std::size_t>(dash) % kPatterns.size()];
  double period = 0;
  for (double p : pattern) period += p;
  const double length = std::hypot(x1 - x0, y1 - y0);
  const int steps = std::max(1, static_cast<int>(std::ceil(length)));
  for (int k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) / steps, at = std::fmod(travelled + t * length, period);
    double edge = 0;
    bool on = true;
    for (std::size_t p = 0; p < pattern.size(); ++p) {
      edge += pattern[p];
      if (at < edge) {
        on = p % 2 == 0;
        break;
      }
    }
    if (on) c.line(x0 + t * (x1 - x0), y0 + t * (y1 - y0), x0 + t * (x1 - x0), y0 + t * (y1 - y0), colour, 3);
  }
  travelled += length;
}

double round_step(double range, int most) {
  const double rough = range / std::max(1, most - 1);
  const double decade = std::pow(10.0, std::floor(std::log10(rough)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * decade * (most - 1) >= range) return m * decade;
  }
  return 10.0 * decade;
}

}  // namespace

std::vector<double> axis_ticks(double lo, double hi, bool log, int most) {
  std::vector<double> ticks;
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi) || most < 2) return ticks;
  if (log && lo > 0) {
    for (double decade = std::pow(10.0, std::floor(std::log10(lo))); decade <= hi * (1 + 1e-12); decade *= 10) {
      for (double m : {1.0, 2.0, 5.0}) {
        const double v = m * decade;
        if (v >= lo * (1 - 1e-12) && v <= hi * (1 + 1e-12)) ticks.push_back(v);
      }
    }
    std::vector<double> powers;
    for (double v : ticks) {
      if (std::abs(std::log10(v) - std::round(std::log10(v))) < 1e-9) powers.push_back(v);
    }
    if (powers.size() >= 3) return powers;
    if (ticks.size() >= 2 && static_cast<int>(ticks.size()) <= most) return ticks;
    ticks.clear();  // less than a decade: round linear ticks
  }
  const double step = round_step(hi - lo, most);
  // Whole multiples of the step, each computed from its index so that no rounding accumulates.
  for (double i = std::ceil(lo / step - 1e-9); i * step <= hi + 1e-9 * step; i += 1) ticks.push_back(i == 0 ? 0.0 : i * step);
  return ticks;
}

int series_dash(std::size_t k) { return static_cast<int>((k / 10 + k) % 4); }

Image plot_series(const std::vector<Series>& series, const PlotOptions& o) {
  if (o.width < 200 || o.height < 200 || o.width > 4096 || o.height > 4096) {
    throw InvalidInput("plot size " + std::to_string(o.width) + " x " + std::to_string(o.height) + " is outside [200, 4096]");
  }
  double x_min = INFINITY, x_max = -INFINITY, y_min = INFINITY, y_max = -INFINITY;
  auto y_of = [&](double y) { return o.log_y ? std::log10(y) : y; };
  for (const Series& s : series) {
    if (s.x.size() != s.y.size()) {
      throw InvalidInput("series \"" + s.name + "\" has " + std::to_string(s.x.size()) + " x and " +
                         std::to_string(s.y.size()) + " y values");
    }
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i]) || (o.log_y && !(s.y[i] > 0))) continue;
      x_min = std::min(x_min, s.x[i]);
      x_max = std::max(x_max, s.x[i]);
      y_min = std::min(y_min, y_of(s.y[i]));
      y_max = std::max(y_max, y_of(s.y[i]));
    }
  }
  if (!std::isfinite(x_min) || !std::isfinite(y_min)) throw InvalidInput("nothing to plot: no finite point in any series");
  if (x_max == x_min) x_max = x_min + 1;
  if (y_max == y_min) y_max = y_min + (y_min == 0 ? 1 : std::abs(y_min) * 0.1);
  const double pad = 0.05 * (y_max - y_min);
  y_min -= pad;
  y_max += pad;

  Canvas c;
  c.image.width = o.width;
  c.image.height = o.height;
  c.image.rgb.assign(static_cast<std::size_t>(o.width) * static_cast<std::size_t>(o.height) * 3, 255);
  const int left = 110, right = o.width - 20, top = 70, bottom = o.height - 60;
  const Eigen::Vector3i black(0, 0, 0), grey(220, 220, 220);
  auto px = [&](double x) { return left + (x - x_min) / (x_max - x_min) * (right - left); };
  auto py = [&](double y) { return bottom - (y_of(y) - y_min) / (y_max - y_min) * (bottom - top); };
  // Ticks at round values: 1, 2 or 5 x 10^n (on a log axis, powers of ten where they are enough).
  for (const double xv : axis_ticks(x_min, x_max, false)) {
    const double gx = px(xv);
    c.line(gx, top, gx, bottom, grey);
    const std::string xs = number(xv);
    c.text(static_cast<int>(gx) - static_cast<int>(xs.size()) * 6, bottom + 8, xs, black);
  }
  const double shown_lo = o.log_y ? std::pow(10.0, y_min) : y_min, shown_hi = o.log_y ? std::pow(10.0, y_max) : y_max;
  for (const double yv : axis_ticks(shown_lo, shown_hi, o.log_y)) {
    const double gy = py(yv);
    c.line(left, gy, right, gy, grey);
    const std::string ys = number(yv);
    c.text(left - 8 - static_cast<int>(ys.size()) * 12, static_cast<int>(gy) - 7, ys, black);
  }
  c.line(left, top, left, bottom, black, 2);
  c.line(left, bottom, right, bottom, black, 2);
  c.text(left, 10, o.title, black, 3);
  c.text((left + right) / 2 - static_cast<int>(o.x_label.size()) * 6, o.height - 28, o.x_label, black);
  c.text(8, top - 22, o.y_label + (o.log_y ? " (log)" : ""), black);
  for (std::size_t k = 0; k < series.size(); ++k) {
    const Eigen::Vector3i colour = kPalette[k % (sizeof kPalette / sizeof kPalette[0])];
    const int dash = series_dash(k);
    const Series& s = series[k];
    bool have = false;
    double lx = 0, ly = 0, travelled = 0;
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i]) || (o.log_y && !(s.y[i] > 0))) {
        have = false;
        continue;
      }
      const double x = px(s.x[i]), y = py(s.y[i]);
      if (have) dashed(c, lx, ly, x, y, colour, dash, travelled);
      lx = x;
      ly = y;
      have = true;
    }
    // Legend, top right.
    const int ly0 = top + 10 + static_cast<int>(k) * 22, lx0 = right - 230;
    double legend = 0;
    dashed(c, lx0, ly0 + 7, lx0 + 40, ly0 + 7, colour, dash, legend);
    c.text(lx0 + 50, ly0, s.name, black);
  }
  return c.image;
}

}  // namespace tstn::eval
