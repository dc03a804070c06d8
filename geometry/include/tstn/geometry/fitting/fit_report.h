// How well a fitted template explains a scan: one-sided distances both ways (mean, 95th percentile,
// max), coverage (the share of the scan within a tolerance of the template), the residual of every
// template vertex, and a verdict. A template that leaves much of the scan unexplained, such as a
// body fitted to a box, is flagged poor, with the reason in words.
#pragma once

#include <string>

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

}  // namespace tstn::geometry
