#include "tstn/geometry/motion/procedural_clips.h"

#include <Eigen/Geometry>

#include <cmath>
#include <functional>

#include "tstn/geometry/core/error.h"

namespace tstn::geometry {
namespace {

using Quat = Eigen::Quaterniond;

double rad(double degrees) { return degrees * M_PI / 180.0; }
Quat rx(double degrees) { return Quat(Eigen::AngleAxisd(rad(degrees), Eigen::Vector3d::UnitX())); }
Quat ry(double degrees) { return Quat(Eigen::AngleAxisd(rad(degrees), Eigen::Vector3d::UnitY())); }
Quat rz(double degrees) { return Quat(Eigen::AngleAxisd(rad(degrees), Eigen::Vector3d::UnitZ())); }

// A smooth bump of height 1 at `centre` with width `width` on a cycle position u in [0, 1).
double bump(double u, double centre, double width) {
  double d = std::fmod(u - centre + 1.5, 1.0) - 0.5;
  return std::exp(-0.5 * d * d / (width * width));
}

// Joint angles of one instant, in degrees, with the conventions of a body facing +Z with its left
// on +X: flexion of hips brings the thigh forward, of knees the shin back, of elbows the forearm
// forward; `swing` brings a lowered arm forward; `lower` brings an arm down from the T-pose.
struct Angles {
  double hip_l = 0, hip_r = 0, knee_l = 0, knee_r = 0, ankle_l = 0, ankle_r = 0;
  double hip_abduct_l = 0, hip_abduct_r = 0;
  double lower_l = 75, lower_r = 75, swing_l = 0, swing_r = 0, elbow_l = 12, elbow_r = 12;
  double lean = 0, twist = 0, yaw = 0, head_nod = 0;
  Eigen::Vector3d root = Eigen::Vector3d::Zero();  // metres
  Quat r_shoulder_extra = Quat::Identity(), r_elbow_extra = Quat::Identity();
  bool right_arm_custom = false;
};

enum J { kPelvis, kSpine, kChest, kNeck, kHead, kLClav, kLSh, kLEl, kLWr, kRClav, kRSh, kREl, kRWr,
         kLHip, kLKnee, kLAnkle, kLToe, kRHip, kRKnee, kRAnkle, kRToe, kCount };

Pose to_pose(const Angles& a) {
  Pose p = Pose::identity(kCount);
  p.rotations[kPelvis] = ry(a.yaw) * rx(a.lean * 0.3);
  p.rotations[kSpine] = ry(-a.twist) * rx(a.lean * 0.4);
  p.rotations[kChest] = ry(-a.twist * 0.5) * rx(a.lean * 0.3);
  p.rotations[kHead] = rx(a.head_nod - a.lean * 0.5);
  p.rotations[kLSh] = rx(-a.swing_l) * rz(-a.lower_l);
  p.rotations[kLEl] = ry(-a.elbow_l);
  if (a.right_arm_custom) {
    p.rotations[kRSh] = a.r_shoulder_extra;
    p.rotations[kREl] = a.r_elbow_extra;
  } else {
    p.rotations[kRSh] = rx(-a.swing_r) * rz(a.lower_r);
    p.rotations[kREl] = ry(a.elbow_r);
  }
  p.rotations[kLHip] = rz(a.hip_abduct_l) * rx(-a.hip_l);
  p.rotations[kRHip] = rz(-a.hip_abduct_r) * rx(-a.hip_r);
  p.rotations[kLKnee] = rx(a.knee_l);
  p.rotations[kRKnee] = rx(a.knee_r);
  p.rotations[kLAnkle] = rx(-a.ankle_l);
  p.rotations[kRAnkle] = rx(-a.ankle_r);
  p.translation = a.root;
  return p;
}

// t: seconds; returns the angles of each clip.
Angles walk(double t, double speed) {
  const double f = 0.9 * speed, phi = 2 * M_PI * f * t;
  Angles a;
  a.hip_l = 5 + 22 * std::sin(phi);
  a.hip_r = 5 - 22 * std::sin(phi);
  a.knee_l = 5 + 45 * std::pow(0.5 + 0.5 * std::sin(phi + 1.3), 2);
  a.knee_r = 5 + 45 * std::pow(0.5 - 0.5 * std::sin(phi + 1.3), 2);
  a.ankle_l = 8 * std::sin(phi - 0.6);
  a.ankle_r = -8 * std::sin(phi - 0.6);
  a.swing_l = -16 * std::sin(phi);
  a.swing_r = 16 * std::sin(phi);
  a.elbow_l = 15 + 8 * std::sin(phi + M_PI);
  a.elbow_r = 15 + 8 * std::sin(phi);
  a.twist = 5 * std::sin(phi);
  a.lean = 3;
  a.root = {0, 0.015 * std::cos(2 * phi) - 0.015, 1.25 * speed * t};
  return a;
}

Angles run(double t, double speed) {
  const double f = 1.4 * speed, phi = 2 * M_PI * f * t;
  Angles a;
  a.hip_l = 15 + 38 * std::sin(phi);
  a.hip_r = 15 - 38 * std::sin(phi);
  a.knee_l = 20 + 80 * std::pow(0.5 + 0.5 * std::sin(phi + 1.2), 2);
  a.knee_r = 20 + 80 * std::pow(0.5 - 0.5 * std::sin(phi + 1.2), 2);
  a.ankle_l = 15 * std::sin(phi - 0.5);
  a.ankle_r = -15 * std::sin(phi - 0.5);
  a.lower_l = a.lower_r = 70;
  a.swing_l = -35 * std::sin(phi);
  a.swing_r = 35 * std::sin(phi);
  a.elbow_l = a.elbow_r = 80;
  a.twist = 8 * std::sin(phi);
  a.lean = 12;
  a.root = {0, 0.045 * std::abs(std::cos(phi)) - 0.06, 3.0 * speed * t};
  return a;
}

Angles jump(double t, double speed) {
  const double u = std::fmod(t * speed / 1.6, 1.0);
  const double crouch = bump(u, 0.22, 0.08) + 0.8 * bump(u, 0.86, 0.07);
  const double flight = bump(u, 0.56, 0.08);
  Angles a;
  a.hip_l = a.hip_r = 70 * crouch + 5 * flight;
  a.knee_l = a.knee_r = 110 * crouch + 15 * flight;
  a.ankle_l = a.ankle_r = 30 * crouch - 25 * flight;
  a.lean = 30 * crouch;
  a.lower_l = a.lower_r = 75 - 60 * flight;
  a.swing_l = a.swing_r = -45 * crouch + 110 * flight;
  a.elbow_l = a.elbow_r = 15 + 20 * crouch;
  a.root = {0, -0.28 * crouch + 0.32 * flight, 0.1 * flight};
  return a;
}

Angles squat(double t, double speed) {
  const double c = 0.5 - 0.5 * std::cos(2 * M_PI * t * speed / 2.5);
  Angles a;
  a.hip_l = a.hip_r = 95 * c;
  a.knee_l = a.knee_r = 115 * c;
  a.ankle_l = a.ankle_r = 28 * c;
  a.hip_abduct_l = a.hip_abduct_r = 8 * c;
  a.lean = 32 * c;
  a.lower_l = a.lower_r = 75 - 65 * c;
  a.swing_l = a.swing_r = 85 * c;
  a.elbow_l = a.elbow_r = 12;
  a.root = {0, -0.38 * c, -0.08 * c};
  return a;
}

Angles wave(double t, double speed) {
  const double phi = 2 * M_PI * 1.5 * speed * t;
  const double raise = 1.0 - std::exp(-3.0 * t);  // lifts the arm over the first half second
  Angles a;
  a.right_arm_custom = true;
  a.r_shoulder_extra = rz(75 * (1 - raise) - 50 * raise) * rx(-10 * raise);
  a.r_elbow_extra = rz(-(70 + 25 * std::sin(phi)) * raise) * ry(12);
  a.head_nod = 3 * std::sin(phi * 0.5);
  a.twist = -6 * raise;
  a.hip_abduct_l = 2 * std::sin(0.5 * phi);
  a.root = {0.01 * std::sin(0.5 * phi), 0, 0};
  return a;
}

Angles kick(double t, double speed) {
  const double u = std::fmod(t * speed / 1.8, 1.0);
  const double chamber = bump(u, 0.35, 0.07), strike = bump(u, 0.5, 0.065);
  Angles a;
  a.hip_r = 50 * chamber + 85 * strike;
  a.knee_r = 90 * chamber + 5 * strike;
  a.ankle_r = -30 * strike;
  a.hip_l = 5 * strike;
  a.knee_l = 10 * (chamber + strike);
  a.lean = -12 * strike;
  a.swing_l = 40 * strike;
  a.swing_r = -30 * strike;
  a.lower_l = a.lower_r = 75 - 25 * strike;
  a.root = {0.02 * strike, -0.03 * (chamber + strike), 0.05 * strike};
  return a;
}

Angles turn(double t, double speed) {
  const double phi = 2 * M_PI * 1.1 * speed * t;
  Angles a;
  a.yaw = 90 * speed * t - 30 * std::sin(2 * M_PI * speed * t * 0.25);
  a.hip_l = 25 * std::max(0.0, std::sin(phi));
  a.hip_r = 25 * std::max(0.0, -std::sin(phi));
  a.knee_l = 45 * std::max(0.0, std::sin(phi));
  a.knee_r = 45 * std::max(0.0, -std::sin(phi));
  a.swing_l = -10 * std::sin(phi);
  a.swing_r = 10 * std::sin(phi);
  a.root = {0, -0.01 * std::abs(std::sin(phi)), 0};
  return a;
}

using ClipFunction = Angles (*)(double, double);

ClipFunction clip_function(const std::string& name) {
  static const std::vector<std::pair<std::string, ClipFunction>> clips = {
      {"walk", walk}, {"run", run}, {"jump", jump}, {"squat", squat},
      {"wave", wave}, {"kick", kick}, {"turn", turn}};
  for (const auto& [n, f] : clips) {
    if (n == name) return f;
  }
  std::string known;
  for (const auto& [n, f] : clips) known += (known.empty() ? "" : ", ") + n;
  throw InvalidInput("unknown procedural clip '" + name + "'", {}, "the clips are " + known);
}

}  // namespace

const std::vector<std::string>& procedural_clip_names() {
  static const std::vector<std::string> names = {"walk", "run", "jump", "squat", "wave", "kick", "turn"};
  return names;
}

Motion procedural_clip(const std::string& name, const Skeleton& skeleton, const JointPositions& joints,
                       const ClipOptions& options) {
  const ClipFunction f = clip_function(name);
  static const char* const kNames[kCount] = {
      "pelvis", "spine", "chest", "neck", "head", "l_clavicle", "l_shoulder", "l_elbow", "l_wrist",
      "r_clavicle", "r_shoulder", "r_elbow", "r_wrist", "l_hip", "l_knee", "l_ankle", "l_toe",
      "r_hip", "r_knee", "r_ankle", "r_toe"};
  if (skeleton.size() != kCount) {
    throw InvalidInput("procedural clips need the procedural body's 21-joint skeleton; this one has " +
                       std::to_string(skeleton.size()) + " joints");
  }
  for (int j = 0; j < kCount; ++j) {
    if (skeleton.names[static_cast<std::size_t>(j)] != kNames[j]) {
      throw InvalidInput("procedural clips need the procedural body's skeleton: joint " +
                         std::to_string(j) + " is '" + skeleton.names[static_cast<std::size_t>(j)] +
                         "', expected '" + kNames[j] + "'");
    }
  }
  if (!(options.seconds > 0) || !(options.fps > 0) || !(options.speed > 0)) {
    throw InvalidInput("clip length, frame rate and speed must be positive");
  }
  Motion m;
  m.skeleton = skeleton;
  m.source = "procedural:" + name;
  m.fps = options.fps;
  m.offsets = offsets_from_joints(skeleton, joints.topRows(kCount));
  m.end_sites.assign(kCount, std::nullopt);
  const int frames = clip_frames(options);
  // Scale translations with the body: the clips are authored for a 0.95 m hip height.
  const double scale = joints(kPelvis, 1) / 0.95;
  for (int k = 0; k < frames; ++k) {
    Angles a = f(k / options.fps, options.speed);
    a.root *= scale;
    m.frames.push_back(to_pose(a));
  }
  return m;
}

int clip_frames(const ClipOptions& options) {
  if (options.seconds * options.fps > kMaxMotionFrames) {
    throw InvalidInput("a clip of " + std::to_string(options.seconds) + " s at " + std::to_string(options.fps) +
                           " fps has more than " + std::to_string(static_cast<long>(kMaxMotionFrames)) + " frames",
                       {}, "ask for a shorter clip or a lower frame rate");
  }
  return std::max(1, static_cast<int>(std::lround(options.seconds * options.fps)));
}

}  // namespace tstn::geometry
