// Random motions: smooth joint-rotation trajectories within per-joint limits, on the SMPL template
// skeleton (tstn/geometry/motion/amass.h), so that retargeting poses any body with them. Each
// angle is a mid-range value plus a sum of three slow sinusoids (0.1 to 0.7 Hz at speed 1) whose
// amplitudes add up to the half range, so it never leaves its limits; frequencies, phases and
// amplitudes are drawn from the seed alone, and frame k depends on k / fps alone. The root turns
// and drifts slowly, and each frame stands its lowest joint on the floor.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "tstn/geometry/motion/motion.h"
#include "tstn/geometry/motion/procedural_clips.h"

namespace tstn::geometry {

// A random motion of options.seconds at options.fps. Throws tstn::InvalidInput for more than
// kMaxMotionFrames frames.
Motion random_motion(std::uint64_t seed, const ClipOptions& options = {});

// The seed of a source named "random" (seed 0) or "random:SEED"; nullopt for any other name.
// Throws tstn::InvalidInput for "random:" followed by anything but a decimal number.
std::optional<std::uint64_t> random_motion_seed(const std::string& source);

}  // namespace tstn::geometry
