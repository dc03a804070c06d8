// CGAL's isotropic remeshing behind a plain Mesh interface, so that CGAL headers stay in one
// translation unit (cgal_remesh.cpp).
#pragma once

#include "tstn/geometry/mesh.h"

namespace tstn::geometry::internal {

// Remeshes a closed manifold triangle mesh towards edges of `target_edge_length` (metres) with
// CGAL::Polygon_mesh_processing::isotropic_remeshing, projecting onto the input surface. The
// result is compacted (vertex indices 0..#V-1 in CGAL's order) and deterministic for a given input.
// Throws tstn::InvalidInput when the input is not a valid polygon mesh.
Mesh isotropic_remesh(const Mesh& mesh, double target_edge_length, int iterations);

}  // namespace tstn::geometry::internal
