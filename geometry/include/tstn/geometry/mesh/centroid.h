// Centroids of a mesh: the mean of its vertices, and the area-weighted centroid of its surface, which
// does not depend on how densely a region is sampled; and centroid alignment of sequences, which the
// evaluation uses to compare shapes root-aligned.
#pragma once

#include <Eigen/Core>

#include "tstn/geometry/mesh/mesh.h"
#include "tstn/geometry/mesh/mesh_sequence.h"

namespace tstn::geometry {

// V  #V by 3 positions. Throws tstn::InvalidInput when V is empty.
Eigen::RowVector3d centroid(const Vertices& V);

// The centroid of the surface as a uniform area density. Throws tstn::InvalidInput when the total
// area is zero.
Eigen::RowVector3d surface_centroid(const Vertices& V, const Faces& F);

// `moved` with every frame translated so that its vertex centroid is `reference`'s frame's (empty
// frames are left). Throws tstn::InvalidInput when the frame counts differ.
MeshSequence align_centroids(const MeshSequence& reference, const MeshSequence& moved);

}  // namespace tstn::geometry
