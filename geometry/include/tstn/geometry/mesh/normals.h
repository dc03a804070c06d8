// Face and vertex normals of a triangle mesh. Vertex normals are the angle-weighted mean of the
// incident face normals (Thürmer and Wüthrich 1998), which does not depend on how a surface is
// triangulated.
#pragma once

#include "tstn/geometry/mesh/mesh.h"

namespace tstn::geometry {

// V  #V by 3 positions, F  #F by 3 triangles
// returns #F by 3 unit normals; a degenerate (zero-area) face gets the zero vector.
Vertices face_normals(const Vertices& V, const Faces& F);

// returns #V by 3 unit normals; a vertex in no non-degenerate face gets the zero vector.
Vertices vertex_normals(const Vertices& V, const Faces& F);

// returns #F areas, in square metres.
Eigen::VectorXd face_areas(const Vertices& V, const Faces& F);

}  // namespace tstn::geometry
