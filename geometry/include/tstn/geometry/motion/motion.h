// A motion: per-frame joint rotations and root translation at a frame rate, on the motion's own
// skeleton (docs/design.md, Motion). Rest frames are world-aligned, so frame rotations are relative to
// the rest pose that `offsets` describes, and a retargeted motion poses a BodyModel directly.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "tstn/geometry/bodies/pose.h"
#include "tstn/geometry/bodies/skeleton.h"

namespace tstn::geometry {

struct Motion {
  Skeleton skeleton;
  // #J by 3: each joint's rest offset from its parent, metres; the root's is its rest position.
  JointPositions offsets;
  // Per joint, the offset of its BVH "End Site" when it has one (leaf bones' tips), metres.
  std::vector<std::optional<Eigen::Vector3d>> end_sites;
  // frames[t].rotations are local rotations relative to rest; frames[t].translation is the root's
  // displacement from its rest position, metres.
  std::vector<Pose> frames;
  double fps = 30.0;
  std::string source;  // where it came from, for messages

  int num_frames() const { return static_cast<int>(frames.size()); }
  double duration() const { return frames.empty() ? 0.0 : (num_frames() - 1) / fps; }
  // Rest positions of the joints: the offsets accumulated from the root.
  JointPositions rest_joints() const;
  // Throws tstn::InvalidInput when sizes disagree (naming the frame) or a value is not finite.
  void validate() const;
};

// Each joint's offset from its parent for rest joints P on `skeleton` (the root's is its position):
// the inverse of Motion::rest_joints.
JointPositions offsets_from_joints(const Skeleton& skeleton, const JointPositions& P);

// The most frames a motion is resampled or generated to: 10^7, about 3.9 days at 30 fps. The
// input's own frame time or length sets the count, so a damaged file must not set the memory.
inline constexpr double kMaxMotionFrames = 1e7;

// How far frame 0 stands from the take when it is a reference pose held before it, as CMU's BVH
// files open with a T-pose: the largest turn of any joint from frame 0 to frame 1, in degrees, when
// that turn exceeds 20 degrees and five times the median of the same measure over the next ten
// frame pairs; 0 when frame 0 belongs to the motion (or there are fewer than 3 frames).
double leading_reference_frame_degrees(const Motion& motion);

// Resamples to `fps` frames per second: spherical interpolation of rotations, linear of the
// translation; the first frame is kept and the last sample lies at or before the end. With
// max_frames > 0 only the first max_frames samples are made. Throws tstn::InvalidInput for a
// non-positive rate, an empty motion, or more than kMaxMotionFrames samples.
Motion resample(const Motion& motion, double fps, long max_frames = 0);

}  // namespace tstn::geometry
