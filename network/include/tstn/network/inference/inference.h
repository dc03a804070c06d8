// Inference over sequences of any length (docs/design.md, Inference): T-frame windows with overlap,
// blended with weights that fall smoothly to the window's ends so that there is no seam between
// windows; the root translation (each frame's vertex centroid) is removed before the network and
// the source's restored after; the identity may be in any pose.
#pragma once

#include <string>

#include "tstn/geometry/mesh/mesh.h"
#include "tstn/geometry/mesh/mesh_sequence.h"
#include "tstn/network/model/modules.h"

namespace tstn::network {

struct InferenceOptions {
  int stride = 0;            // frames between window starts; 0: half the window (at least 1)
  int windows_per_batch = 8; // windows evaluated together
  std::string device = "cpu";
};

// identity  #V_id by 3, motion T frames of #V. Throws tstn::InvalidInput when the motion's vertex
// count differs from the model's template (both counts in the message), when the identity's
// differs and the model cannot take another topology, or when `faces` (if given) differ from the
// motion's.
geometry::MeshSequence transfer_sequence(Generator generator, const geometry::Vertices& identity,
                                         const geometry::MeshSequence& motion, const InferenceOptions& options = {},
                                         const geometry::Faces* template_faces = nullptr);

}  // namespace tstn::network
