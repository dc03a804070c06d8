// Scans with a known answer: a mesh whose true template positions are known (a posed body),
// remeshed to another topology with CGAL's isotropic remeshing, with noise along the normals, holes
// cut out, or sampled as a point cloud. The fitting tests and `tstn bench fitting` are built on
// them; a host can check its own pipeline the same way.
#pragma once

#include <cstdint>

#include "tstn/geometry/fitting/scan.h"

namespace tstn::geometry {

struct SyntheticScanOptions {
  double edge_length = 0.02;    // metres: the remeshed scan's target edge; 0 keeps the input's topology
  double noise = 0.0;           // metres: standard deviation of the displacement along each normal
  double hole_fraction = 0.0;   // share of the surface area cut away, in `holes` round holes
  int holes = 4;
  int cloud_points = 0;         // > 0: a point cloud of this many points, area-uniform on the surface
  bool cloud_normals = false;   // give the cloud the surface's normals
  std::uint64_t seed = 1;
};

// truth  the surface to scan (its vertex order is what the fit must recover, not the scan's).
Scan synthetic_scan(const Mesh& truth, const SyntheticScanOptions& options = {});

}  // namespace tstn::geometry
