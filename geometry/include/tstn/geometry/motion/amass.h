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
  // The SMPL-family model the motion was captured with: gives the rest skeleton at the file's
  // betas. Without it the rest skeleton is a template T-pose of adult proportions (SMPL's rest
  // pose is a T-pose with zero rotations), which retargets the rotations onto any body, with the
  // root translation scaled by the two skeletons' leg lengths.
  const BodyModel* body = nullptr;
  // Read only the frames of the first `max_seconds` (0: all), so that a trim bounds the memory a
  // long file takes (the frames are inflated from the archive only that far).
  double max_seconds = 0.0;
};

// The SMPL-family skeleton (24 joints for SMPL, 52 for SMPL+H, 55 for SMPL-X) at the template
// rest described above, with no frames. Throws tstn::InvalidInput for another joint count.
Motion smpl_template_motion(int num_joints);

// Throws tstn::IoError for a missing file and tstn::InvalidInput naming the key and the expected
// shape when poses, trans or mocap_framerate are missing or misshapen.
Motion read_amass(const std::filesystem::path& path, const AmassReadOptions& options = {});

}  // namespace tstn::geometry
