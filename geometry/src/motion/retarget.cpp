#include "tstn/geometry/motion/retarget.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include "tstn/geometry/bodies/linear_blend_skinning.h"
#include "tstn/geometry/core/error.h"
#include "tstn/geometry/core/internal/text_parse.h"
#include "tstn/geometry/motion/biovision.h"

namespace tstn::geometry {
namespace {

// The frame spanned by an up direction and a lateral one (Gram-Schmidt), as columns x, y, z.
Eigen::Matrix3d frame(const Eigen::Vector3d& up, const Eigen::Vector3d& lateral) {
  const Eigen::Vector3d y = up.normalized();
  const Eigen::Vector3d x = (lateral - lateral.dot(y) * y).normalized();
  Eigen::Matrix3d F;
  F.col(0) = x;
  F.col(1) = y;
  F.col(2) = x.cross(y);
  return F;
}

// At most 40 names, each escaped and cut (internal::printable): names come from the files, and 10^5
// of them once made a 789 KB message (issue 29, defects 18 and 27).
std::string joined(const std::vector<std::string>& names) {
  std::string out;
  const std::size_t shown = std::min<std::size_t>(names.size(), 40);
  for (std::size_t k = 0; k < shown; ++k) out += (k ? ", " : "") + internal::printable(names[k]);
  if (names.size() > shown) out += " and " + std::to_string(names.size() - shown) + " more";
  return out;
}

// The file and line of the map's pair for body joint `joint` (issue 29, defect 26: errors name the
// map's line where there is one), or `otherwise` for a map given in code.
ErrorLocation map_line(const RetargetOptions& options, const std::string& joint, const ErrorLocation& otherwise) {
  const auto line = options.joint_map_lines.find(joint);
  return line != options.joint_map_lines.end() ? line->second : otherwise;
}

// For each body joint, the source joint it follows (-1: none): the guessed map with the given one
// over it. Every problem goes into one message.
std::vector<int> resolve_joints(const Motion& motion, const Skeleton& body, const RetargetOptions& options) {
  const Skeleton& source = motion.skeleton;
  JointMapGuess guess = guess_joint_map(body, source);
  for (const auto& [b, m] : options.joint_map) {
    if (body.find(b) < 0) {
      throw InvalidInput("the joint map names the body joint " + internal::printable(b) + ", which the " +
                             options.body_name + " skeleton lacks",
                         map_line(options, b, {}), "its joints are: " + joined(body.names));
    }
    if (!m.empty() && source.find(m) < 0) {
      throw InvalidInput("the joint map names the motion's joint " + internal::printable(m) + " (for " +
                             internal::printable(b) + "), which the motion lacks",
                         map_line(options, b, {motion.source}),
                         "the joints of the motion" +
                             (motion.source.empty() ? std::string() : " " + internal::printable(motion.source)) +
                             " are: " + joined(source.names));
    }
    guess.map[b] = m;
    const std::string placed = b + " (";
    guess.unplaced.erase(std::remove_if(guess.unplaced.begin(), guess.unplaced.end(),
                                        [&placed](const std::string& u) { return u.compare(0, placed.size(), placed) == 0; }),
                         guess.unplaced.end());
  }
  if (!guess.unplaced.empty()) {
    throw InvalidInput("cannot map the motion onto the " + options.body_name + " skeleton: no joint of the motion was found for " +
                           joined(guess.unplaced),
                       {motion.source},
                       "the motion's joints are: " + joined(source.names) + "; pass a joint map (--joint-map FILE): " +
                           kJointMapFormat);
  }
  std::vector<int> src(static_cast<std::size_t>(body.size()), -1);
  for (const auto& [b, m] : guess.map) {
    if (!m.empty()) src[static_cast<std::size_t>(body.find(b))] = source.find(m);
  }
  // Issue 29, defect 19: a map line "pelvis -" left the root unmapped, and -1 became an index.
  if (src[0] < 0) {
    throw InvalidInput("the joint map leaves the body's root joint " + body.names[0] +
                           " unmapped, but the root carries the motion's translation",
                       map_line(options, body.names[0], {motion.source}),
                       "map " + body.names[0] + " to the motion's root joint (" + source.names[0] + ")");
  }
  return src;
}
// Each body joint's rest-pose correction C_b, which turns the body's rest bone direction into the
// source's (C_b d_body = d_source). S: the source's rest joints.
std::vector<Eigen::Matrix3d> rest_corrections(const Skeleton& body, const JointPositions& body_joints,
                                              const JointPositions& S, const std::vector<int>& src) {
  const int J = body.size();
  auto at = [](const std::vector<int>& v, int i) { return v[static_cast<std::size_t>(i)]; };
  std::vector<Eigen::Matrix3d> correction(static_cast<std::size_t>(J), Eigen::Matrix3d::Identity());
  // A joint's reference descendants: the nearest mapped ones that sit apart from it in both rest
  // poses (MakeHuman's LHipJoint starts where Hips does, CMU's too), so each gives a direction.
  std::function<void(int, int, std::vector<int>&)> mapped_below = [&](int b, int j, std::vector<int>& out) {
    for (int c : body.children(j)) {
      const int m = at(src, c);
      const bool apart = m >= 0 && (body_joints.row(c) - body_joints.row(b)).norm() > 1e-6 &&
                         (S.row(m) - S.row(at(src, b))).norm() > 1e-6;
      if (apart) out.push_back(c);
      else mapped_below(b, c, out);
    }
  };
  for (int b = 0; b < J; ++b) {
    const int p = body.parents[static_cast<std::size_t>(b)];
    Eigen::Matrix3d& C = correction[static_cast<std::size_t>(b)];
    std::vector<int> below;
    if (at(src, b) >= 0) mapped_below(b, b, below);
    if (below.empty()) {  // unmapped, or nothing mapped below: the parent's correction
      C = p < 0 ? Eigen::Matrix3d::Identity() : correction[static_cast<std::size_t>(p)];
      continue;
    }
    const int m = at(src, b);
    auto dir_body = [&](int c) { return Eigen::Vector3d((body_joints.row(c) - body_joints.row(b)).transpose()); };
    auto dir_src = [&](int c) { return Eigen::Vector3d((S.row(at(src, c)) - S.row(m)).transpose()); };
    if (p < 0 && below.size() >= 3) {
      // The root: a full frame from the most upward child and the two others (the hips).
      std::size_t up = 0;
      for (std::size_t k = 1; k < below.size(); ++k) {
        if (dir_body(below[k]).normalized().y() > dir_body(below[up]).normalized().y()) up = k;
      }
      std::vector<int> side;
      for (std::size_t k = 0; k < below.size(); ++k) if (k != up) side.push_back(below[k]);
      const Eigen::Matrix3d Fb = frame(dir_body(below[up]), dir_body(side[0]) - dir_body(side[1]));
      const Eigen::Matrix3d Fs = frame(dir_src(below[up]), dir_src(side[0]) - dir_src(side[1]));
      C = Fs * Fb.transpose();
      continue;
    }
    Eigen::Vector3d db = Eigen::Vector3d::Zero(), ds = Eigen::Vector3d::Zero();
    for (int c : below) {
      db += dir_body(c).normalized();
      ds += dir_src(c).normalized();
    }
    // The least rotation relative to the parent's correction, so that a source resting turned
    // away from the body turns every bone with its root instead of twisting the limbs.
    const Eigen::Matrix3d Cp = p < 0 ? Eigen::Matrix3d::Identity() : correction[static_cast<std::size_t>(p)];
    C = Cp * Eigen::Quaterniond::FromTwoVectors(db, Cp.transpose() * ds).toRotationMatrix();
  }
  return correction;
}

// Forward kinematics of one source frame: global rotations Gs and joint positions.
void source_globals(const Motion& motion, const Skeleton& source, const Pose& frame_pose, std::vector<Eigen::Matrix3d>& Gs,
                    std::vector<Eigen::Vector3d>& position) {
  for (int m = 0; m < source.size(); ++m) {
    const std::size_t mi = static_cast<std::size_t>(m);
    const int p = source.parents[mi];
    const Eigen::Matrix3d R = frame_pose.rotations[mi].normalized().toRotationMatrix();
    const Eigen::Vector3d offset = motion.offsets.row(m).transpose();
    if (p < 0) {
      Gs[mi] = R;
      position[mi] = offset + frame_pose.translation;
    } else {
      const std::size_t pi = static_cast<std::size_t>(p);
      Gs[mi] = Gs[pi] * R;
      position[mi] = position[pi] + Gs[pi] * offset;
    }
  }
}

// The body's local rotations for the source's global ones: G_b = G_m C_b, so that the body's bone
// points where the source's bone points (G_b d_b = G_m d_s); unmapped joints follow their parent.
Pose body_pose(const Skeleton& body, const std::vector<int>& src, const std::vector<Eigen::Matrix3d>& correction,
               const std::vector<Eigen::Matrix3d>& Gs, std::vector<Eigen::Matrix3d>& Gb) {
  const int J = body.size();
  Pose pose = Pose::identity(J);
  for (int b = 0; b < J; ++b) {
    const std::size_t bi = static_cast<std::size_t>(b);
    const int p = body.parents[bi];
    const int m = src[bi];
    if (m >= 0) {
      Gb[bi] = Gs[static_cast<std::size_t>(m)] * correction[bi];
    } else {
      Gb[bi] = p < 0 ? Eigen::Matrix3d::Identity() : Gb[static_cast<std::size_t>(p)];
    }
    const Eigen::Matrix3d local = p < 0 ? Gb[bi] : Eigen::Matrix3d(Gb[static_cast<std::size_t>(p)].transpose() * Gb[bi]);
    pose.rotations[bi] = Eigen::Quaterniond(local);
  }
  return pose;
}

// A root's height above the lowest of the joints.
double hip_height(const JointPositions& P, int root) { return P(root, 1) - P.col(1).minCoeff(); }

// Hip to ankle (or to knee, without feet), the mean of both sides; 0 without legs.
double leg_length(const JointPositions& P, const SkeletonAnchors& a) {
  double sum = 0;
  int sides = 0;
  for (int s = 0; s < 2; ++s) {
    if (a.thigh[s] < 0 || a.shin[s] < 0) continue;
    double length = (P.row(a.shin[s]) - P.row(a.thigh[s])).norm();
    if (a.foot[s] >= 0) length += (P.row(a.foot[s]) - P.row(a.shin[s])).norm();
    sum += length;
    ++sides;
  }
  return sides ? sum / sides : 0.0;
}

// At most `n` frame indices spread over the motion.
std::vector<int> some_frames(const Motion& m, int n) {
  std::vector<int> out;
  const int T = m.num_frames();
  const int step = std::max(1, T / n);
  for (int t = 0; t < T; t += step) out.push_back(t);
  return out;
}

Eigen::Vector3d unit_y(const JointPositions& P, int from, int to) {
  return Eigen::Vector3d((P.row(to) - P.row(from)).transpose()).normalized();
}

// How far a pose is from standing upright: 0 with vertical legs and spine, up to 2 per bone.
double lean(const JointPositions& P, const SkeletonAnchors& a) {
  double score = 0;
  for (int s = 0; s < 2; ++s) {
    if (a.thigh[s] >= 0 && a.shin[s] >= 0) score += 1 + unit_y(P, a.thigh[s], a.shin[s]).y();
    if (a.shin[s] >= 0 && a.foot[s] >= 0) score += 1 + unit_y(P, a.shin[s], a.foot[s]).y();
  }
  // The spine and neck bone by bone, so that the chosen rest does not bow the head.
  std::vector<int> chain = {a.root};
  chain.insert(chain.end(), a.spine.begin(), a.spine.end());
  chain.insert(chain.end(), a.neck.begin(), a.neck.end());
  chain.push_back(a.head);
  for (std::size_t k = 1; k < chain.size(); ++k) {
    if (chain[k - 1] >= 0 && chain[k] >= 0 && (P.row(chain[k]) - P.row(chain[k - 1])).norm() > 1e-9) {
      score += 1 - unit_y(P, chain[k - 1], chain[k]).y();
    }
  }
  return score;
}

// The motion's rest when its zero-rotation pose stands upright (CMU, SMPL), else its most upright
// frame.
Motion with_standing_rest(const Motion& m, const SkeletonAnchors& a) {
  const JointPositions rest = m.rest_joints();
  if (lean(rest, a) < 0.6) return m;
  int best = 0;
  double best_lean = std::numeric_limits<double>::infinity();
  for (int t : some_frames(m, 500)) {
    const double l = lean(posed_joints(m.skeleton, rest, m.frames[static_cast<std::size_t>(t)]), a);
    if (l < best_lean) {
      best_lean = l;
      best = t;
    }
  }
  return rest_from_frame(m, best);
}

}  // namespace

Motion to_y_up(const Motion& motion) {
  const SkeletonAnchors a = find_anchors(motion.skeleton);
  const int low[2] = {a.foot[0] >= 0 ? a.foot[0] : a.shin[0], a.foot[1] >= 0 ? a.foot[1] : a.shin[1]};
  if (a.head < 0 || low[0] < 0 || low[1] < 0 || motion.frames.empty()) return motion;
  Eigen::Vector3d up = Eigen::Vector3d::Zero();
  const JointPositions rest = motion.rest_joints();
  for (int t : some_frames(motion, 200)) {
    const JointPositions P = posed_joints(motion.skeleton, rest, motion.frames[static_cast<std::size_t>(t)]);
    up += (P.row(a.head) - 0.5 * (P.row(low[0]) + P.row(low[1]))).transpose();
  }
  Eigen::Index axis = 0;
  up.cwiseAbs().maxCoeff(&axis);
  const double sign = up(axis) > 0 ? 1.0 : -1.0;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  if (axis == 0) R = Eigen::AngleAxisd(sign * M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  if (axis == 1 && sign < 0) R = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  if (axis == 2) R = Eigen::AngleAxisd(-sign * M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  if (R.isIdentity()) return motion;
  // Conjugating every rotation by R and turning every vector turns each posed joint by R.
  Motion out = motion;
  const Eigen::Quaterniond q(R);
  out.offsets = (motion.offsets * R.transpose()).eval();
  for (auto& e : out.end_sites) {
    if (e) e = R * *e;
  }
  for (auto& f : out.frames) {
    for (auto& r : f.rotations) r = q * r * q.conjugate();
    f.translation = R * f.translation;
  }
  return out;
}

Motion rest_from_frame(const Motion& motion, int frame) {
  if (frame < 0 || frame >= motion.num_frames()) {
    throw InvalidInput("frame " + std::to_string(frame) + " is outside the motion's " + std::to_string(motion.num_frames()) +
                       " frames", {motion.source});
  }
  const Skeleton& s = motion.skeleton;
  const std::size_t J = static_cast<std::size_t>(s.size());
  std::vector<Eigen::Matrix3d> G(J);
  std::vector<Eigen::Vector3d> position(J);
  source_globals(motion, s, motion.frames[static_cast<std::size_t>(frame)], G, position);
  Motion out = motion;
  for (std::size_t j = 0; j < J; ++j) {
    const int p = s.parents[j];
    if (p >= 0) out.offsets.row(static_cast<Eigen::Index>(j)) = (G[static_cast<std::size_t>(p)] * motion.offsets.row(static_cast<Eigen::Index>(j)).transpose()).transpose();
    if (out.end_sites[j]) out.end_sites[j] = G[j] * *motion.end_sites[j];
  }
  std::vector<Eigen::Quaterniond> Gq(J);
  for (std::size_t j = 0; j < J; ++j) Gq[j] = Eigen::Quaterniond(G[j]).normalized();
  // L'_j = G_p(ref) L_j G_j(ref)^T keeps every global rotation's action on the old offsets.
  for (auto& f : out.frames) {
    for (std::size_t j = 0; j < J; ++j) {
      const int p = s.parents[j];
      const Eigen::Quaterniond Gp = p < 0 ? Eigen::Quaterniond::Identity() : Gq[static_cast<std::size_t>(p)];
      f.rotations[j] = (Gp * f.rotations[j].normalized() * Gq[j].conjugate()).normalized();
    }
  }
  return out;
}

double detect_metres_per_unit(const Motion& motion) {
  const double legs = leg_length(motion.rest_joints(), find_anchors(motion.skeleton));
  if (!(legs > 0)) return 1.0;
  double best = 1.0, best_error = std::numeric_limits<double>::infinity();
  for (double unit : {1.0, 0.1, 0.01, 0.001, 0.0254, 0.3048, kCmuUnit}) {
    const double error = std::abs(std::log(legs * unit / 0.85));
    if (error < best_error) {
      best_error = error;
      best = unit;
    }
  }
  return best;
}

Motion scale_motion(Motion motion, double factor) {
  motion.offsets *= factor;
  for (auto& e : motion.end_sites) {
    if (e) *e *= factor;
  }
  for (auto& f : motion.frames) f.translation *= factor;
  return motion;
}

std::vector<Pose> retarget(const Motion& input, const Skeleton& body, const JointPositions& body_joints,
                           const RetargetOptions& options) {
  input.validate();
  if (input.offsets.cwiseAbs().maxCoeff() == 0.0) {
    throw InvalidInput("the motion has no rest skeleton (all offsets are zero)", {input.source},
                       "give a motion with joint offsets");
  }
  const SkeletonAnchors source_anchors = find_anchors(input.skeleton);
  const Motion motion = with_standing_rest(to_y_up(input), source_anchors);
  const Skeleton& source = motion.skeleton;
  const std::vector<int> src = resolve_joints(motion, body, options);
  const JointPositions S = motion.rest_joints();
  const std::vector<Eigen::Matrix3d> correction = rest_corrections(body, body_joints, S, src);

  // The root translation scales with the legs (hip heights without legs).
  const double source_legs = leg_length(S, source_anchors);
  const double body_legs = leg_length(body_joints, find_anchors(body));
  double scale = source_legs > 1e-9 && body_legs > 1e-9 ? body_legs / source_legs : 0.0;
  if (scale == 0.0) {
    const double source_height = hip_height(S, src[0]);
    scale = source_height > 1e-9 ? hip_height(body_joints, 0) / source_height : 1.0;
  }
  // Floors: the lowest joint the source reaches over the whole motion, and the body's lowest rest
  // joint. The body's root keeps the source root's scaled height above the floor.
  double source_floor = std::numeric_limits<double>::infinity();
  const double body_floor = body_joints.col(1).minCoeff();

  std::vector<Pose> out;
  out.reserve(motion.frames.size());
  std::vector<Eigen::Matrix3d> Gs(static_cast<std::size_t>(source.size())), Gb(static_cast<std::size_t>(body.size()));
  std::vector<Eigen::Vector3d> position(static_cast<std::size_t>(source.size()));
  for (const Pose& frame_pose : motion.frames) {
    source_globals(motion, source, frame_pose, Gs, position);
    Pose pose = body_pose(body, src, correction, Gs, Gb);
    for (const auto& p : position) source_floor = std::min(source_floor, p.y());
    pose.translation = scale * position[static_cast<std::size_t>(src[0])] - body_joints.row(0).transpose();
    out.push_back(std::move(pose));
  }
  for (Pose& pose : out) pose.translation.y() += body_floor - scale * source_floor;
  return out;
}

}  // namespace tstn::geometry
