// Small closed meshes built in code: for tests, examples and the demo when no body is at hand.
#pragma once

#include "tstn/geometry/mesh/mesh.h"

namespace tstn::geometry {

// The axis-aligned cube [-h, h]^3 with h = size/2: 8 vertices, 12 outward-facing triangles.
Mesh make_cube(double size = 1.0);

// A unit-radius icosphere: the icosahedron with each triangle split into four `subdivisions` times,
// vertices projected to the sphere. 10*4^s + 2 vertices, 20*4^s outward-facing triangles.
Mesh make_icosphere(int subdivisions = 2, double radius = 1.0);

}  // namespace tstn::geometry
