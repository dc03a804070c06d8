// The symmetric Hausdorff distance between two triangle surfaces (not just their vertices), by
// CGAL::Polygon_mesh_processing::bounded_error_symmetric_Hausdorff_distance: the true distance lies
// within `bound` of `value`. Reported as a bounded-error figure (docs/design.md, Evaluation).
#pragma once

#include "tstn/geometry/mesh/mesh.h"

namespace tstn::eval {

struct SurfaceHausdorffResult {
  double value = 0.0;  // estimate, metres
  double bound = 0.0;  // |true distance - value| <= bound, metres
};

struct SurfaceHausdorffOptions {
  double error_bound = 1e-4;  // metres; smaller is slower
};

// A, B  triangle meshes (any vertex counts and connectivity). Throws tstn::InvalidInput for an
// empty mesh, a face index out of range or a non-positive bound.
SurfaceHausdorffResult surface_hausdorff(const geometry::Mesh& A, const geometry::Mesh& B,
                                         const SurfaceHausdorffOptions& options = {});

}  // namespace tstn::eval
