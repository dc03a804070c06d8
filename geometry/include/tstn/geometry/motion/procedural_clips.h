// A library of smooth procedural motions on the procedural body's skeleton (load_motion retargets
// them onto any other body): walk, run, jump, squat, wave,
// kick and turn. Each is built from smooth periodic joint curves (not noise), starts from a
// relaxed stance and can be any length.
#pragma once

#include <string>
#include <vector>

#include "tstn/geometry/motion/motion.h"

namespace tstn::geometry {

// The clip names, in a fixed order.
const std::vector<std::string>& procedural_clip_names();

struct ClipOptions {
  double seconds = 2.0;  // length
  double fps = 30.0;     // frame rate
  double speed = 1.0;    // tempo multiplier
};

// The frames a generated motion of these options has (at least 1). Throws tstn::InvalidInput for
// more than kMaxMotionFrames.
int clip_frames(const ClipOptions& options);

// A clip on the procedural body's skeleton with rest joints `joints` (a body's joints(beta)).
// Throws tstn::InvalidInput for an unknown name (listing the known ones) or a skeleton without the
// procedural body's joint names.
Motion procedural_clip(const std::string& name, const Skeleton& skeleton,
                       const JointPositions& joints, const ClipOptions& options = {});

}  // namespace tstn::geometry
