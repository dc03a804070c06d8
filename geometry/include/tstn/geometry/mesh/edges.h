// The undirected edge list of a triangle mesh, each edge once, sorted lexicographically.
// L_int (docs/design.md, Losses) and the intrinsic edge error iterate over exactly this list.
#pragma once

#include "tstn/geometry/mesh/mesh.h"

namespace tstn::geometry {

// F  #F by 3 triangles
// returns #E by 2 edges with E(e,0) < E(e,1), sorted by (E(e,0), E(e,1)).
Edges edges(const Faces& F);

}  // namespace tstn::geometry
