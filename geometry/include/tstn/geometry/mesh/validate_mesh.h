// The checks every mesh passes on its way in: not empty, face indices in range, finite coordinates.
// Degenerate faces are legal but suspicious, so they are counted and logged as a warning.
#pragma once

#include "tstn/geometry/core/error.h"
#include "tstn/geometry/mesh/mesh.h"

namespace tstn::geometry {

struct MeshValidation {
  Eigen::Index degenerate_faces = 0;  // faces with a repeated index or zero area
  Eigen::Index first_degenerate = -1; // index of the first such face, or -1
};

// The vertex checks alone, for a point cloud: not empty, finite coordinates.
void validate_points(const Vertices& V, const ErrorLocation& where = {});

// Throws tstn::InvalidInput (naming `where` and the offending vertex or face) when the mesh is
// empty, has a face index outside [0, #V) or a NaN/Inf coordinate. Logs a warning for degenerate
// faces (unless `warn_degenerate` is false) and returns their count.
MeshValidation validate_mesh(const Mesh& mesh, const ErrorLocation& where = {},
                             bool warn_degenerate = true);

}  // namespace tstn::geometry
