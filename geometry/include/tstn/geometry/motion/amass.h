// AMASS motions (.npz with poses, trans, betas, mocap_framerate): axis-angle rotations per SMPL
// joint (T x 72 for SMPL, T x 156 for SMPL+H, T x 165 for SMPL-X) and the root translation.
// AMASS is Z-up; the reader turns it to tstn's Y-up.
#pragma once

#include <filesystem>

#include "tstn/geometry/bodies/body_model.h"
#include "tstn/geometry/motion/motion.h"

namespace tstn::geometry {

struct AmassReadOptions {
  bool z_up = true;  // rotate from AMASS's Z-up to Y-up
  // The SMPL-family model the motion was captured with: gives the rest skeleton (at the file's
  // betas), which retargeting onto other bodies needs. Without it the offsets are zero and the
  // motion can only drive a body with the same skeleton.
  const BodyModel* body = nullptr;
};

// Throws tstn::IoError for a missing file and tstn::InvalidInput naming the key and the expected
// shape when poses, trans or mocap_framerate are missing or misshapen.
Motion read_amass(const std::filesystem::path& path, const AmassReadOptions& options = {});

}  // namespace tstn::geometry
