// Polygonises the zero level set of an implicit function on a regular grid by marching tetrahedra
// (six Kuhn tetrahedra per cell). Unlike marching cubes it has no ambiguous cases, so a level set
// that stays clear of the grid's border gives a closed, manifold, outward-oriented mesh.
#pragma once

#include <functional>

#include <Eigen/Core>

#include "tstn/geometry/mesh/mesh.h"

namespace tstn::geometry::internal {

// f       implicit function, negative inside
// lo, hi  corners of the sampled box (metres); the surface must lie strictly inside it
// spacing grid step (metres)
// Vertices are ordered by the grid edge they lie on, so the output is deterministic.
Mesh marching_tetrahedra(const std::function<double(const Eigen::Vector3d&)>& f,
                         const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double spacing);

// Keeps the face-connected component with the most faces and drops unused vertices, keeping the
// order of the rest.
Mesh largest_component(const Mesh& mesh);

}  // namespace tstn::geometry::internal
