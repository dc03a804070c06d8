// Fitting the body's template to a CGAL::Surface_mesh scan of any topology (geometry/fitting), and
// the fitted template back as a Surface_mesh in the template's vertex order, with each vertex's
// distance to the scan as a property map. Header-only; link tstn::cgal.
#pragma once

#include <CGAL/Surface_mesh.h>

#include <string>

#include "tstn/cgal/surface_mesh.h"
#include "tstn/geometry/fitting/fit_template.h"

namespace tstn::cgal {

// The scan as the fitting takes it (vertex normals computed). Throws tstn::InvalidInput as to_mesh.
template <typename Point>
geometry::Scan to_scan(const CGAL::Surface_mesh<Point>& scan, const std::string& what = "the scan") {
  return geometry::make_scan(to_mesh(scan, what), what);
}

// One-shot: fit_template(body, scan, options).fitted is the template on the scan.
template <typename Point>
geometry::FitTemplateResult fit_template(const geometry::BodyModel& body, const CGAL::Surface_mesh<Point>& scan,
                                         const geometry::FitTemplateOptions& options = {}) {
  return geometry::fit_template(body, to_scan(scan), options);
}

// The fitted template as a Surface_mesh (vertex i is template vertex i), with the residual (metres)
// in the vertex property map `residual_map`.
template <typename Point>
CGAL::Surface_mesh<Point> fitted_surface_mesh(const geometry::FitTemplateResult& fit,
                                              const std::string& residual_map = "v:tstn_fit_residual") {
  using SM = CGAL::Surface_mesh<Point>;
  SM out = to_surface_mesh<Point>(fit.fitted);
  auto [map, created] = out.template add_property_map<typename SM::Vertex_index, double>(residual_map, 0.0);
  (void)created;
  Eigen::Index i = 0;
  for (auto v : out.vertices()) map[v] = fit.report.residual(i++);
  return out;
}

}  // namespace tstn::cgal
