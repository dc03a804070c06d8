// How well a fitted template explains a scan: one-sided distances both ways (mean, 95th percentile,
// max), coverage (the share of the scan within a tolerance of the template), the residual of every
// template vertex, and a verdict. Both directions count: a template that leaves much of the scan
// unexplained (a body fitted to a box) is poor, and so is one whose body lies off the scan (a body
// fitted to a line, whose points it covers). So is a shape outside the body's range (judge_shape).
#pragma once

#include <string>

#include "tstn/geometry/bodies/body_model.h"
#include "tstn/geometry/fitting/scan.h"
#include "tstn/geometry/fitting/surface_search.h"

namespace tstn::geometry {

struct DistanceSummary {
  double mean = 0.0, p95 = 0.0, max = 0.0;  // metres
  Eigen::Index count = 0;
};

struct FitReportOptions {
  double coverage_tolerance = 0.01;  // metres: a scan point this close to the template is covered
  double poor_p95 = 0.02;            // metres: a scan-to-template 95th percentile above this is poor
  double poor_coverage = 0.9;        // a coverage below this is poor
  // metres: a template-to-scan mean above this is poor. The mean, not a percentile: a scan's holes
  // put a few template vertices far from it (10 % of the surface missing puts 5 % beyond 6 cm), a
  // line or a scan of part of the body puts many. Loosen it for a scan of one side or a torso. A point
  // cloud's limit adds its spacing (the median distance of a point to its nearest neighbour), which
  // a vertex between the samples lies from them on a perfect fit.
  double poor_template_mean = 0.02;
  // A shape parameter farther than this share of its range outside BodyModel::shape_parameter_ranges
  // is poor.
  double shape_margin = 0.05;
};

struct FitReport {
  DistanceSummary scan_to_template;  // every scan point to the fitted template's surface
  DistanceSummary template_to_scan;  // every template vertex to the scan (its surface, or nearest point)
  double coverage = 0.0;             // share of scan points within coverage_tolerance
  double coverage_tolerance = 0.0;
  Eigen::VectorXd residual;          // #V each template vertex's distance to the scan, metres
  bool poor = false;
  std::string problem;               // why it is poor; empty otherwise
};

FitReport fit_report(const Mesh& fitted, const Scan& scan, const SurfaceSearch& search, const FitReportOptions& options = {});

// Flags `report` poor, unless it is already, when a shape parameter of beta lies outside the body's
// range (by more than options.shape_margin of it), naming the parameter, its value and the range.
void judge_shape(const BodyModel& body, const Eigen::VectorXd& beta, const FitReportOptions& options, FitReport& report);

}  // namespace tstn::geometry
