#include "tstn/geometry/fitting/fit_report.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "tstn/geometry/core/parallel_for.h"

namespace tstn::geometry {
namespace {

DistanceSummary summarise(std::vector<double> d) {
  DistanceSummary s;
  s.count = static_cast<Eigen::Index>(d.size());
  if (d.empty()) return s;
  double sum = 0.0;
  for (double x : d) sum += x;
  s.mean = sum / static_cast<double>(d.size());
  s.max = *std::max_element(d.begin(), d.end());
  const std::size_t k = std::min(d.size() - 1, static_cast<std::size_t>(std::ceil(0.95 * static_cast<double>(d.size()))) - 1);
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(k), d.end());
  s.p95 = d[k];
  return s;
}

std::string centimetres(double m) {
  std::ostringstream out;
  out.precision(3);
  out << 100.0 * m << " cm";
  return out.str();
}

}  // namespace

FitReport fit_report(const Mesh& fitted, const Scan& scan, const SurfaceSearch& search, const FitReportOptions& o) {
  FitReport r;
  r.coverage_tolerance = o.coverage_tolerance;
  r.residual.resize(fitted.V.rows());
  parallel_for(fitted.V.rows(), [&](std::ptrdiff_t begin, std::ptrdiff_t end) {
    for (std::ptrdiff_t i = begin; i < end; ++i) r.residual(i) = std::sqrt(search.closest(fitted.V.row(i).transpose()).squared_distance);
  }, 512);
  r.template_to_scan = summarise(std::vector<double>(r.residual.data(), r.residual.data() + r.residual.size()));

  const SurfaceSearch on_template(make_scan(fitted, "the fitted template"));
  std::vector<double> back(static_cast<std::size_t>(scan.points.rows()));
  parallel_for(scan.points.rows(), [&](std::ptrdiff_t begin, std::ptrdiff_t end) {
    for (std::ptrdiff_t j = begin; j < end; ++j) {
      back[static_cast<std::size_t>(j)] = std::sqrt(on_template.closest(scan.points.row(j).transpose()).squared_distance);
    }
  }, 512);
  r.coverage = back.empty() ? 0.0
                            : static_cast<double>(std::count_if(back.begin(), back.end(), [&](double d) { return d <= o.coverage_tolerance; })) /
                                  static_cast<double>(back.size());
  r.scan_to_template = summarise(std::move(back));
  if (r.scan_to_template.p95 > o.poor_p95) {
    r.poor = true;
    r.problem = "5 % of the scan lies farther than " + centimetres(r.scan_to_template.p95) + " from the fitted body (limit " +
                centimetres(o.poor_p95) + ")";
  } else if (r.coverage < o.poor_coverage) {
    r.poor = true;
    std::ostringstream out;
    out.precision(3);
    out << "only " << 100.0 * r.coverage << " % of the scan lies within " << centimetres(o.coverage_tolerance)
        << " of the fitted body (limit " << 100.0 * o.poor_coverage << " %)";
    r.problem = out.str();
  } else {
    // A cloud's samples lie apart: a template vertex between them is up to about their spacing from
    // the nearest one even on a perfect fit, so a sparse cloud's limit grows by its spacing.
    const double spacing = search.cloud_spacing();
    const double limit = o.poor_template_mean + spacing;
    if (r.template_to_scan.mean > limit) {
      r.poor = true;
      r.problem = "the fitted body lies " + centimetres(r.template_to_scan.mean) + " from the scan on average (limit " +
                  centimetres(limit) + (spacing > 0 ? ", the cloud's spacing of " + centimetres(spacing) + " included" : "") +
                  "): the scan is not of a whole body, or the body does not fit it";
    }
  }
  return r;
}

void judge_shape(const BodyModel& body, const Eigen::VectorXd& beta, const FitReportOptions& o, FitReport& r) {
  if (r.poor) return;
  const auto names = body.shape_parameter_names();
  const auto ranges = body.shape_parameter_ranges();
  for (Eigen::Index k = 0; k < beta.size() && k < static_cast<Eigen::Index>(ranges.size()); ++k) {
    const BodyModel::ShapeRange& range = ranges[static_cast<std::size_t>(k)];
    // A share of the range's width; of one unit where the range has no end.
    const double width = range.hi - range.lo;
    const double margin = o.shape_margin * (std::isfinite(width) ? width : 1.0);
    if (beta(k) >= range.lo - margin && beta(k) <= range.hi + margin) continue;
    std::ostringstream out;
    out.precision(3);
    out << "the fitted shape's " << names[static_cast<std::size_t>(k)] << " is " << beta(k) << ", outside the "
        << body.name() << " body's range [" << range.lo << ", " << range.hi
        << "]: no person of this body's kind explains the scan";
    r.poor = true;
    r.problem = out.str();
    return;
  }
}

}  // namespace tstn::geometry
