#include "tstn/geometry/motion/motion.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "tstn/geometry/core/error.h"
#include "tstn/geometry/core/median.h"

namespace tstn::geometry {

JointPositions Motion::rest_joints() const {
  JointPositions P(offsets.rows(), 3);
  for (Eigen::Index j = 0; j < offsets.rows(); ++j) {
    const int p = skeleton.parents[static_cast<std::size_t>(j)];
    P.row(j) = offsets.row(j);
    if (p >= 0) P.row(j) += P.row(p);
  }
  return P;
}

JointPositions offsets_from_joints(const Skeleton& skeleton, const JointPositions& P) {
  JointPositions offsets = P;
  for (Eigen::Index j = 0; j < P.rows(); ++j) {
    const int p = skeleton.parents[static_cast<std::size_t>(j)];
    if (p >= 0) offsets.row(j) -= P.row(p);
  }
  return offsets;
}

void Motion::validate() const {
  skeleton.validate(source.empty() ? "motion" : source);
  const int J = skeleton.size();
  if (offsets.rows() != J) {
    throw InvalidInput("the motion has " + std::to_string(offsets.rows()) + " offsets for " +
                       std::to_string(J) + " joints", {source});
  }
  if (!(fps > 0) || !std::isfinite(fps)) {
    throw InvalidInput("the frame rate must be positive, got " + std::to_string(fps), {source});
  }
  for (int t = 0; t < num_frames(); ++t) {
    const Pose& p = frames[static_cast<std::size_t>(t)];
    if (static_cast<int>(p.rotations.size()) != J) {
      throw InvalidInput("frame has " + std::to_string(p.rotations.size()) + " rotations for " +
                         std::to_string(J) + " joints", {source, -1, t});
    }
    bool finite = p.translation.allFinite();
    for (const auto& q : p.rotations) finite = finite && q.coeffs().allFinite();
    if (!finite) throw InvalidInput("frame has a NaN or infinite value", {source, -1, t});
  }
}

namespace {

// The largest turn of any joint between two frames, in degrees.
double largest_turn_degrees(const Pose& a, const Pose& b) {
  double most = 0.0;
  for (std::size_t j = 0; j < a.rotations.size() && j < b.rotations.size(); ++j) {
    most = std::max(most, a.rotations[j].angularDistance(b.rotations[j]));
  }
  return most * 180.0 / M_PI;
}

}  // namespace

double leading_reference_frame_degrees(const Motion& motion) {
  const int n = motion.num_frames();
  if (n < 3) return 0.0;
  const double first = largest_turn_degrees(motion.frames[0], motion.frames[1]);
  std::vector<double> next;
  for (int t = 1; t + 1 < n && t <= 10; ++t) {
    next.push_back(largest_turn_degrees(motion.frames[static_cast<std::size_t>(t)], motion.frames[static_cast<std::size_t>(t + 1)]));
  }
  const double typical = median(std::move(next));
  return first > 20.0 && first > 5.0 * typical ? first : 0.0;
}

Motion resample(const Motion& motion, double fps, long max_frames) {
  if (!(fps > 0) || !std::isfinite(fps)) {
    throw InvalidInput("the target frame rate must be positive, got " + std::to_string(fps),
                       {motion.source});
  }
  if (motion.frames.empty()) throw InvalidInput("cannot resample an empty motion", {motion.source});
  // Everything but the frames: a copy of those cost as much as the motion (320 MB for a 20 MB BVH
  // of 10^5 frames of 100 joints; issue 29, defect 15).
  Motion out;
  out.skeleton = motion.skeleton;
  out.offsets = motion.offsets;
  out.end_sites = motion.end_sites;
  out.source = motion.source;
  out.fps = fps;
  const double duration = motion.duration();
  double samples = std::floor(duration * fps + 1e-9) + 1;
  if (max_frames > 0) samples = std::min(samples, static_cast<double>(max_frames));
  if (!std::isfinite(samples) || samples > kMaxMotionFrames) {
    throw InvalidInput("at " + std::to_string(fps) + " fps the motion's " + std::to_string(duration) + " s make " +
                           std::to_string(samples) + " frames, more than " + std::to_string(static_cast<long>(kMaxMotionFrames)),
                       {motion.source}, "check the file's frame time, or ask for fewer frames (--frames)");
  }
  const int count = static_cast<int>(samples);
  const int last = motion.num_frames() - 1;
  out.frames.reserve(static_cast<std::size_t>(count));
  for (int k = 0; k < count; ++k) {
    const double position = k * motion.fps / fps;  // in source frames
    const int i = std::min(static_cast<int>(std::floor(position)), last);
    const int j = std::min(i + 1, last);
    const double a = position - i;
    const Pose& p = motion.frames[static_cast<std::size_t>(i)];
    const Pose& q = motion.frames[static_cast<std::size_t>(j)];
    Pose r;
    r.translation = (1.0 - a) * p.translation + a * q.translation;
    r.rotations.resize(p.rotations.size());
    for (std::size_t n = 0; n < p.rotations.size(); ++n) {
      r.rotations[n] = p.rotations[n].slerp(a, q.rotations[n]);
    }
    out.frames.push_back(std::move(r));
  }
  return out;
}

}  // namespace tstn::geometry
