#include "tstn/geometry/motion/retarget.h"

#include <Eigen/Geometry>

#include <functional>
#include <limits>
#include <string>

#include "tstn/geometry/core/error.h"

namespace tstn::geometry {
namespace {

// 3ds Max release name -> MotionBuilder release name.
const std::map<std::string, std::string>& max_to_motionbuilder() {
  static const std::map<std::string, std::string> m = {
      {"LeftHip", "LeftUpLeg"},      {"LeftKnee", "LeftLeg"},       {"LeftAnkle", "LeftFoot"},
      {"LeftToe", "LeftToeBase"},    {"RightHip", "RightUpLeg"},    {"RightKnee", "RightLeg"},
      {"RightAnkle", "RightFoot"},   {"RightToe", "RightToeBase"},  {"lowerback", "LowerBack"},
      {"Chest", "Spine"},            {"Chest2", "Spine1"},          {"lowerneck", "Neck"},
      {"Neck", "Neck1"},             {"LeftCollar", "LeftShoulder"}, {"LeftShoulder", "LeftArm"},
      {"LeftElbow", "LeftForeArm"},  {"LeftWrist", "LeftHand"},     {"lhand", "LeftFingerBase"},
      {"RightCollar", "RightShoulder"}, {"RightShoulder", "RightArm"},
      {"RightElbow", "RightForeArm"}, {"RightWrist", "RightHand"},  {"rhand", "RightFingerBase"}};
  return m;
}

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

}  // namespace

Skeleton canonical_cmu_skeleton(const Skeleton& skeleton) {
  if (skeleton.find("LeftUpLeg") >= 0 || skeleton.find("LeftHip") < 0) return skeleton;
  Skeleton out = skeleton;
  for (auto& name : out.names) {
    const auto it = max_to_motionbuilder().find(name);
    if (it != max_to_motionbuilder().end()) name = it->second;
  }
  return out;
}

JointMap cmu_joint_map(const std::string& body_name) {
  if (body_name == "procedural") {
    return {{"pelvis", "Hips"},          {"spine", "LowerBack"},      {"chest", "Spine1"},
            {"neck", "Neck"},            {"head", "Head"},            {"l_clavicle", "LeftShoulder"},
            {"l_shoulder", "LeftArm"},   {"l_elbow", "LeftForeArm"},  {"l_wrist", "LeftHand"},
            {"r_clavicle", "RightShoulder"}, {"r_shoulder", "RightArm"},
            {"r_elbow", "RightForeArm"}, {"r_wrist", "RightHand"},    {"l_hip", "LeftUpLeg"},
            {"l_knee", "LeftLeg"},       {"l_ankle", "LeftFoot"},     {"l_toe", "LeftToeBase"},
            {"r_hip", "RightUpLeg"},     {"r_knee", "RightLeg"},      {"r_ankle", "RightFoot"},
            {"r_toe", "RightToeBase"}};
  }
  if (body_name == "makehuman") {
    // The cmu_mb rig uses the MotionBuilder names themselves.
    JointMap m;
    for (const char* n :
         {"Hips", "LHipJoint", "LeftUpLeg", "LeftLeg", "LeftFoot", "LeftToeBase", "RHipJoint",
          "RightUpLeg", "RightLeg", "RightFoot", "RightToeBase", "LowerBack", "Spine", "Spine1",
          "Neck", "Neck1", "Head", "LeftShoulder", "LeftArm", "LeftForeArm", "LeftHand",
          "LeftFingerBase", "LThumb", "RightShoulder", "RightArm", "RightForeArm", "RightHand",
          "RightFingerBase", "RThumb"}) {
      m[n] = n;
    }
    m["LeftHandFinger1"] = "LFingers";
    m["RightHandFinger1"] = "RFingers";
    return m;
  }
  throw InvalidInput("there is no built-in CMU joint map for the body '" + body_name + "'", {},
                     "pass a joint map");
}

JointMap smpl_joint_map(const std::string& body_name) {
  JointMap m;
  const char* sides[2][2] = {{"left", "l"}, {"right", "r"}};
  if (body_name == "procedural") {
    m = {{"pelvis", "pelvis"}, {"spine", "spine1"}, {"chest", "spine3"}, {"neck", "neck"}, {"head", "head"}};
    for (const auto& s : sides) {
      const std::string a = s[0], b = s[1];
      m[b + "_clavicle"] = a + "_collar";
      m[b + "_shoulder"] = a + "_shoulder";
      m[b + "_elbow"] = a + "_elbow";
      m[b + "_wrist"] = a + "_wrist";
      m[b + "_hip"] = a + "_hip";
      m[b + "_knee"] = a + "_knee";
      m[b + "_ankle"] = a + "_ankle";
      m[b + "_toe"] = a + "_foot";
    }
    return m;
  }
  if (body_name == "makehuman") {
    m = {{"Hips", "pelvis"}, {"LowerBack", "spine1"}, {"Spine", "spine2"}, {"Spine1", "spine3"},
         {"Neck", "neck"}, {"Head", "head"}};
    for (const auto& [side, cmu] : {std::pair<std::string, std::string>{"left", "Left"}, {"right", "Right"}}) {
      m[cmu + "Shoulder"] = side + "_collar";
      m[cmu + "Arm"] = side + "_shoulder";
      m[cmu + "ForeArm"] = side + "_elbow";
      m[cmu + "Hand"] = side + "_wrist";
      m[cmu + "UpLeg"] = side + "_hip";
      m[cmu + "Leg"] = side + "_knee";
      m[cmu + "Foot"] = side + "_ankle";
      m[cmu + "ToeBase"] = side + "_foot";
    }
    return m;
  }
  throw InvalidInput("there is no built-in SMPL joint map for the body '" + body_name + "'", {}, "pass a joint map");
}

namespace {

// For each body joint, the source joint it follows (-1: none). Every problem goes into one message.
std::vector<int> resolve_joints(const Motion& motion, const Skeleton& source, const Skeleton& body, const JointMap& map,
                                const RetargetOptions& options) {
  std::vector<int> src(static_cast<std::size_t>(body.size()), -1);
  std::string missing;
  for (const auto& [body_name, source_name] : map) {
    const int b = body.find(body_name);
    const int m = source.find(source_name);
    if (b < 0) continue;  // a map may name joints this body lacks (MakeHuman's finger bones)
    if (m < 0) {
      missing += (missing.empty() ? "" : ", ") + source_name + " (for " + body_name + ")";
      continue;
    }
    src[static_cast<std::size_t>(b)] = m;
  }
  if (src[0] < 0 && missing.empty()) missing = "a joint for the body's root " + body.names[0];
  if (!missing.empty()) {
    std::string have;
    for (const auto& n : motion.skeleton.names) have += (have.empty() ? "" : ", ") + n;
    throw InvalidInput("cannot map the motion onto the " + options.body_name + " skeleton: it lacks " + missing,
                       {motion.source}, "its joints are: " + have + "; pass a joint map");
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
    C = Eigen::Quaterniond::FromTwoVectors(db, ds).toRotationMatrix();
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

}  // namespace

std::vector<Pose> retarget(const Motion& motion, const Skeleton& body, const JointPositions& body_joints,
                           const RetargetOptions& options) {
  motion.validate();
  if (motion.offsets.cwiseAbs().maxCoeff() == 0.0) {
    throw InvalidInput("the motion has no rest skeleton (all offsets are zero)", {motion.source},
                       "for AMASS, pass the SMPL-family model it was captured with, or use that body");
  }
  const Skeleton source = canonical_cmu_skeleton(motion.skeleton);
  const bool smpl = source.find("pelvis") >= 0 && source.find("left_hip") >= 0;
  const JointMap map = !options.joint_map.empty() ? options.joint_map
                       : smpl ? smpl_joint_map(options.body_name) : cmu_joint_map(options.body_name);
  const std::vector<int> src = resolve_joints(motion, source, body, map, options);
  const JointPositions S = motion.rest_joints();
  const std::vector<Eigen::Matrix3d> correction = rest_corrections(body, body_joints, S, src);

  // Hip heights above the lowest rest joint scale the root translation.
  const double source_height = hip_height(S, src[0]);
  const double scale = source_height > 1e-9 ? hip_height(body_joints, 0) / source_height : 1.0;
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
