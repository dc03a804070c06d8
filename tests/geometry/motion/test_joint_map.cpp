// The joint mapper (tstn/geometry/motion/joint_map.h) on the naming conventions users bring, and
// retargeting every shared mocap clip with no map file.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <filesystem>

#include "tstn/geometry/bodies/linear_blend_skinning.h"
#include "tstn/geometry/bodies/makehuman_body.h"
#include "tstn/geometry/bodies/procedural_body.h"
#include "tstn/geometry/bodies/smpl_body.h"
#include "tstn/geometry/motion/biovision.h"
#include "tstn/geometry/motion/joint_map.h"
#include "tstn/geometry/motion/motion_source.h"
#include "tstn/geometry/motion/procedural_clips.h"
#include "tstn/geometry/motion/random_motion.h"
#include "tstn/geometry/motion/retarget.h"
#include "joint_tables.h"
#include "test_support.h"

namespace tstn::geometry {
namespace {

namespace fs = std::filesystem;
using test::expect_error;

const ProceduralBody& body() {
  static const ProceduralBody b(ProceduralBodyOptions{600});
  return b;
}

Skeleton skeleton(std::vector<std::pair<const char*, int>> joints) {
  Skeleton s;
  for (const auto& [name, parent] : joints) {
    s.names.push_back(name);
    s.parents.push_back(parent);
  }
  return s;
}

// CMU, MotionBuilder release (also MakeHuman's cmu_mb rig).
Skeleton motionbuilder() {
  return skeleton({{"Hips", -1}, {"LHipJoint", 0}, {"LeftUpLeg", 1}, {"LeftLeg", 2}, {"LeftFoot", 3}, {"LeftToeBase", 4},
                   {"RHipJoint", 0}, {"RightUpLeg", 6}, {"RightLeg", 7}, {"RightFoot", 8}, {"RightToeBase", 9},
                   {"LowerBack", 0}, {"Spine", 11}, {"Spine1", 12}, {"Neck", 13}, {"Neck1", 14}, {"Head", 15},
                   {"LeftShoulder", 13}, {"LeftArm", 17}, {"LeftForeArm", 18}, {"LeftHand", 19}, {"LeftFingerBase", 20},
                   {"LFingers", 21}, {"LThumb", 20}, {"RightShoulder", 13}, {"RightArm", 24}, {"RightForeArm", 25},
                   {"RightHand", 26}, {"RightFingerBase", 27}, {"RFingers", 28}, {"RThumb", 27}});
}

// CMU, 3ds Max release: LeftHip is the thigh below LHipJoint, LeftShoulder the upper arm.
Skeleton max_release() {
  return skeleton({{"Hips", -1}, {"LHipJoint", 0}, {"LeftHip", 1}, {"LeftKnee", 2}, {"LeftAnkle", 3}, {"LeftToe", 4},
                   {"RHipJoint", 0}, {"RightHip", 6}, {"RightKnee", 7}, {"RightAnkle", 8}, {"RightToe", 9},
                   {"lowerback", 0}, {"Chest", 11}, {"Chest2", 12}, {"lowerneck", 13}, {"Neck", 14}, {"Head", 15},
                   {"LeftCollar", 13}, {"LeftShoulder", 17}, {"LeftElbow", 18}, {"LeftWrist", 19}, {"lhand", 20},
                   {"LFingers", 21}, {"LThumb", 20}, {"RightCollar", 13}, {"RightShoulder", 24}, {"RightElbow", 25},
                   {"RightWrist", 26}, {"rhand", 27}, {"RFingers", 28}, {"RThumb", 27}});
}

// Character Creator: twist and share bones beside the chain, the neck made of twist bones.
Skeleton character_creator() {
  return skeleton({{"RL_BoneRoot", -1}, {"CC_Base_Hip", 0}, {"CC_Base_Pelvis", 1}, {"CC_Base_L_Thigh", 2},
                   {"CC_Base_L_Calf", 3}, {"CC_Base_L_Foot", 4}, {"CC_Base_L_ToeBaseShareBone", 5}, {"CC_Base_L_ToeBase", 5},
                   {"CC_Base_L_BigToe1", 7}, {"CC_Base_L_CalfTwist01", 4}, {"CC_Base_L_KneeShareBone", 4},
                   {"CC_Base_L_ThighTwist01", 3}, {"CC_Base_R_Thigh", 2}, {"CC_Base_R_Calf", 12}, {"CC_Base_R_Foot", 13},
                   {"CC_Base_R_ToeBase", 14}, {"CC_Base_Waist", 1}, {"CC_Base_Spine01", 16}, {"CC_Base_Spine02", 17},
                   {"CC_Base_NeckTwist01", 18}, {"CC_Base_NeckTwist02", 19}, {"CC_Base_Head", 20}, {"CC_Base_FacialBone", 21},
                   {"CC_Base_L_Clavicle", 18}, {"CC_Base_L_Upperarm", 23}, {"CC_Base_L_Forearm", 24},
                   {"CC_Base_L_ForearmTwist01", 25}, {"CC_Base_L_ElbowShareBone", 25}, {"CC_Base_L_Hand", 25},
                   {"CC_Base_L_Mid1", 28}, {"CC_Base_L_UpperarmTwist01", 24}, {"CC_Base_R_Clavicle", 18},
                   {"CC_Base_R_Upperarm", 31}, {"CC_Base_R_Forearm", 32}, {"CC_Base_R_Hand", 33}, {"CC_Base_R_RibsTwist", 18}});
}

// Unreal's mannequin: side suffixes, IK bones under the root.
Skeleton unreal() {
  return skeleton({{"root", -1}, {"pelvis", 0}, {"thigh_l", 1}, {"calf_l", 2}, {"foot_l", 3}, {"ball_l", 4},
                   {"thigh_twist_01_l", 2}, {"thigh_r", 1}, {"calf_r", 7}, {"foot_r", 8}, {"ball_r", 9}, {"spine_01", 1},
                   {"spine_02", 11}, {"spine_03", 12}, {"clavicle_l", 13}, {"upperarm_l", 14}, {"lowerarm_l", 15},
                   {"hand_l", 16}, {"clavicle_r", 13}, {"upperarm_r", 18}, {"lowerarm_r", 19}, {"hand_r", 20},
                   {"neck_01", 13}, {"head", 22}, {"ik_foot_root", 0}, {"ik_foot_l", 24}, {"ik_foot_r", 24}});
}

TEST(JointMap, NamesSplitAtCaseChangesPunctuationAndDigits) {
  EXPECT_EQ(name_parts("LeftUpLeg"), (std::vector<std::string>{"left", "up", "leg"}));
  EXPECT_EQ(name_parts("CC_Base_L_Thigh"), (std::vector<std::string>{"cc", "base", "l", "thigh"}));
  EXPECT_EQ(name_parts("LHipJoint"), (std::vector<std::string>{"l", "hip", "joint"}));
  EXPECT_EQ(name_parts("mixamorig:LeftForeArm"), (std::vector<std::string>{"mixamorig", "left", "fore", "arm"}));
  EXPECT_EQ(name_parts("spine_01"), (std::vector<std::string>{"spine", "01"}));
  EXPECT_EQ(name_parts("DEF-upper_arm.L"), (std::vector<std::string>{"def", "upper", "arm", "l"}));
  EXPECT_EQ(name_parts("lowerneck"), (std::vector<std::string>{"lower", "neck"}));
}

// The tables tstn once shipped by hand are what the guess finds.
TEST(JointMap, CmuReleasesOnTheProceduralBodyGiveTheHandMadeTable) {
  const JointMap& expected = test::procedural_to_motionbuilder();
  const JointMapGuess mb = guess_joint_map(body().skeleton(), motionbuilder());
  EXPECT_EQ(mb.map, expected);
  EXPECT_TRUE(mb.unplaced.empty());
  // The 3ds Max release: the same joints under their other names.
  const std::map<std::string, std::string> max_names = {
      {"LeftUpLeg", "LeftHip"}, {"LeftLeg", "LeftKnee"}, {"LeftFoot", "LeftAnkle"}, {"LeftToeBase", "LeftToe"},
      {"RightUpLeg", "RightHip"}, {"RightLeg", "RightKnee"}, {"RightFoot", "RightAnkle"}, {"RightToeBase", "RightToe"},
      {"LowerBack", "lowerback"}, {"Spine1", "Chest2"}, {"Neck", "lowerneck"}, {"LeftShoulder", "LeftCollar"},
      {"LeftArm", "LeftShoulder"}, {"LeftForeArm", "LeftElbow"}, {"LeftHand", "LeftWrist"},
      {"RightShoulder", "RightCollar"}, {"RightArm", "RightShoulder"}, {"RightForeArm", "RightElbow"},
      {"RightHand", "RightWrist"}, {"Hips", "Hips"}, {"Head", "Head"}};
  JointMap expected_max;
  for (const auto& [b, s] : expected) expected_max[b] = max_names.at(s);
  EXPECT_EQ(guess_joint_map(body().skeleton(), max_release()).map, expected_max);
}

TEST(JointMap, SmplOntoTheCmuRigGivesTheHandMadeTable) {
  Skeleton smpl;
  smpl.names = smpl_joint_names(24);
  smpl.parents = {-1, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 9, 9, 12, 13, 14, 16, 17, 18, 19, 20, 21};
  JointMap expected = {{"Hips", "pelvis"}, {"LowerBack", "spine1"}, {"Spine", "spine2"}, {"Spine1", "spine3"},
                       {"Neck", "neck"}, {"Head", "head"}};
  for (const auto& [side, cmu] : {std::pair<std::string, std::string>{"left", "Left"}, {"right", "Right"}}) {
    expected[cmu + "Shoulder"] = side + "_collar";
    expected[cmu + "Arm"] = side + "_shoulder";
    expected[cmu + "ForeArm"] = side + "_elbow";
    expected[cmu + "Hand"] = side + "_wrist";  // not left_hand, the finger base below it
    expected[cmu + "UpLeg"] = side + "_hip";
    expected[cmu + "Leg"] = side + "_knee";
    expected[cmu + "Foot"] = side + "_ankle";
    expected[cmu + "ToeBase"] = side + "_foot";  // SMPL's foot joint is the toe
  }
  EXPECT_EQ(guess_joint_map(motionbuilder(), smpl).map, expected);
}

TEST(JointMap, CharacterCreatorAndUnrealLeaveTwistShareAndIkBonesOut) {
  const JointMap cc = guess_joint_map(body().skeleton(), character_creator()).map;
  EXPECT_EQ(cc.at("pelvis"), "CC_Base_Hip");  // the common ancestor of thighs and spine, not Pelvis
  EXPECT_EQ(cc.at("spine"), "CC_Base_Waist");
  EXPECT_EQ(cc.at("chest"), "CC_Base_Spine02");
  EXPECT_EQ(cc.at("neck"), "CC_Base_NeckTwist01");  // a twist bone that is the neck itself
  EXPECT_EQ(cc.at("l_hip"), "CC_Base_L_Thigh");
  EXPECT_EQ(cc.at("l_knee"), "CC_Base_L_Calf");
  EXPECT_EQ(cc.at("l_toe"), "CC_Base_L_ToeBase");
  EXPECT_EQ(cc.at("l_shoulder"), "CC_Base_L_Upperarm");
  EXPECT_EQ(cc.at("l_elbow"), "CC_Base_L_Forearm");
  EXPECT_EQ(cc.at("r_wrist"), "CC_Base_R_Hand");
  const JointMap ue = guess_joint_map(body().skeleton(), unreal()).map;
  EXPECT_EQ(ue.at("pelvis"), "pelvis");
  EXPECT_EQ(ue.at("l_hip"), "thigh_l");
  EXPECT_EQ(ue.at("l_ankle"), "foot_l");  // not ik_foot_l, which is no child of the calf
  EXPECT_EQ(ue.at("l_toe"), "ball_l");
  EXPECT_EQ(ue.at("r_shoulder"), "upperarm_r");
  EXPECT_EQ(ue.at("r_elbow"), "lowerarm_r");
  EXPECT_EQ(ue.at("spine"), "spine_01");
  EXPECT_EQ(ue.at("chest"), "spine_03");
  EXPECT_EQ(ue.at("neck"), "neck_01");
}

TEST(JointMap, FileFormatAndItsErrors) {
  const JointMapFile m = parse_joint_map("# body source\nl_hip  Bip01_L_Thigh\n\nr_hip Bip01_R_Thigh # right\nl_toe -\n", "m.txt");
  EXPECT_EQ(m.map, (JointMap{{"l_hip", "Bip01_L_Thigh"}, {"r_hip", "Bip01_R_Thigh"}, {"l_toe", ""}}));
  EXPECT_EQ(m.lines.at("l_hip").line, 2);
  EXPECT_EQ(m.lines.at("l_toe").line, 5);
  EXPECT_EQ(m.lines.at("l_toe").file, "m.txt");
  expect_error<InvalidInput>([] { parse_joint_map("l_hip a\nr_hip\n", "m.txt"); },
                             {"m.txt:2", "found 1 words", "BODY_JOINT SOURCE_JOINT"});
  expect_error<InvalidInput>([] { parse_joint_map("l_hip a\nl_hip b\n", "m.txt"); }, {"m.txt:2", "l_hip is mapped twice"});
  expect_error<IoError>([] { read_joint_map("/nonexistent/map.txt"); }, {"/nonexistent/map.txt"});
  // Issue 29, defect 27: names with control bytes were echoed raw.
  expect_error<InvalidInput>([] { parse_joint_map("l_hip a\nr_hip \x01\xff\n", "m.txt"); },
                             {"m.txt:2", "'\\x01\\xff'", "control characters"});
}

// A map file places what names cannot: a skeleton in a language of its own.
TEST(JointMap, AFileMapPlacesAnUnguessableSkeleton) {
  const Motion clip = procedural_clip("walk", body().skeleton(), body().joints(Eigen::VectorXd()));
  Motion renamed = clip;
  JointMap map;
  for (auto& name : renamed.skeleton.names) {
    map[name] = "j" + std::to_string(map.size());
    name = map[name];
  }
  const JointPositions P = body().joints(Eigen::VectorXd());
  expect_error<InvalidInput>([&] { retarget(renamed, body().skeleton(), P, {}); }, {"pelvis (root)", "l_knee (left shin)"});
  RetargetOptions options;
  options.joint_map = map;
  // Issue 29, defect 19: "pelvis -" left the root unmapped, and its -1 was used as an index.
  RetargetOptions rootless = options;
  rootless.joint_map["pelvis"] = "";
  expect_error<InvalidInput>([&] { retarget(renamed, body().skeleton(), P, rootless); }, {"root joint pelvis", "unmapped"});
  // Read from a file, the error names the line that unmaps the root.
  std::string text;
  for (const auto& [b, m] : rootless.joint_map) text += b + " " + (m.empty() ? "-" : m) + "\n";
  const JointMapFile file = parse_joint_map(text, "map.txt");
  rootless.joint_map = file.map;
  rootless.joint_map_lines = file.lines;
  const long line = file.lines.at("pelvis").line;
  expect_error<InvalidInput>([&] { retarget(renamed, body().skeleton(), P, rootless); },
                             {"map.txt:" + std::to_string(line), "root joint pelvis"});
  const std::vector<Pose> poses = retarget(renamed, body().skeleton(), P, options);
  const double shift = poses[0].translation.y() - clip.frames[0].translation.y();
  for (std::size_t t = 0; t < poses.size(); t += 7) {
    JointPositions b = posed_joints(body().skeleton(), P, poses[t]);
    b.col(1).array() -= shift;
    EXPECT_LT((posed_joints(body().skeleton(), P, clip.frames[t]) - b).cwiseAbs().maxCoeff(), 1e-9) << t;
  }
}

Motion walk_on_the_body() { return procedural_clip("walk", body().skeleton(), body().joints(Eigen::VectorXd())); }

JointPositions motion_joints(const Motion& m, int t) {
  return posed_joints(m.skeleton, m.rest_joints(), m.frames[static_cast<std::size_t>(t)]);
}

TEST(Retarget, TurningToYUpAndRebasingTheRestKeepThePosedJoints) {
  const Motion walk = walk_on_the_body();
  // The same walk recorded Z up: every joint turned by +90 degrees about X.
  const Eigen::Matrix3d R = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  Motion z_up = walk;
  const Eigen::Quaterniond q(R);
  z_up.offsets = (walk.offsets * R.transpose()).eval();
  for (auto& f : z_up.frames) {
    for (auto& r : f.rotations) r = q * r * q.conjugate();
    f.translation = R * f.translation;
  }
  const Motion back = to_y_up(z_up);
  const Motion rebased = rest_from_frame(walk, 10);
  for (int t = 0; t < walk.num_frames(); t += 5) {
    EXPECT_LT((motion_joints(back, t) - motion_joints(walk, t)).cwiseAbs().maxCoeff(), 1e-9) << t;
    EXPECT_LT((motion_joints(rebased, t) - motion_joints(walk, t)).cwiseAbs().maxCoeff(), 1e-9) << t;
  }
  for (const auto& r : rebased.frames[10].rotations) EXPECT_LT(r.angularDistance(Eigen::Quaterniond::Identity()), 1e-9);
  // Retargeting does both itself: the Z-up walk drives the body as the Y-up one does.
  const JointPositions P = body().joints(Eigen::VectorXd());
  const std::vector<Pose> a = retarget(walk, body().skeleton(), P, {}), b = retarget(z_up, body().skeleton(), P, {});
  for (std::size_t t = 0; t < a.size(); t += 5) {
    EXPECT_LT((posed_joints(body().skeleton(), P, a[t]) - posed_joints(body().skeleton(), P, b[t])).cwiseAbs().maxCoeff(), 1e-6);
  }
}

TEST(Retarget, UnitsAreFoundFromTheLegs) {
  const Motion walk = walk_on_the_body();  // metres
  EXPECT_EQ(detect_metres_per_unit(walk), 1.0);
  EXPECT_EQ(detect_metres_per_unit(scale_motion(walk, 100.0)), 0.01);
  EXPECT_EQ(detect_metres_per_unit(scale_motion(walk, 1.0 / 0.0254)), 0.0254);
  EXPECT_EQ(detect_metres_per_unit(scale_motion(walk, 1.0 / kCmuUnit)), kCmuUnit);
}

// How the retargeted body moves: upright, on the floor, sides kept, knees bending forward with the
// thigh turned the same way (a twist of the thigh would turn the kneecap away).
struct Plausibility {
  double upright = 0, grounded = 0, sides = 0, knees_forward = 0;
  int bent = 0;
};

Plausibility judge(const Skeleton& s, const JointPositions& P, const std::vector<Pose>& poses) {
  const SkeletonAnchors a = find_anchors(s);
  const double height = P(a.head, 1) - P.col(1).minCoeff();
  Plausibility out;
  int n = 0;
  for (std::size_t t = 0; t < poses.size(); t += 3, ++n) {
    const JointPositions X = posed_joints(s, P, poses[t]);
    out.upright += X(a.head, 1) - 0.5 * (X(a.foot[0], 1) + X(a.foot[1], 1)) > 0.5 * height;
    out.grounded += std::abs(X.col(1).minCoeff() - P.col(1).minCoeff()) < 0.25;
    const Eigen::Vector3d lateral = (X.row(a.thigh[0]) - X.row(a.thigh[1])).transpose();
    out.sides += (X.row(a.foot[0]) - X.row(a.foot[1])).dot(lateral.transpose()) > -0.05;
    // Global rotations along the chain to the thighs.
    std::vector<Eigen::Matrix3d> G(static_cast<std::size_t>(s.size()));
    for (int j = 0; j < s.size(); ++j) {
      const Eigen::Matrix3d L = poses[t].rotations[static_cast<std::size_t>(j)].toRotationMatrix();
      const int p = s.parents[static_cast<std::size_t>(j)];
      G[static_cast<std::size_t>(j)] = p < 0 ? L : Eigen::Matrix3d(G[static_cast<std::size_t>(p)] * L);
    }
    for (int side = 0; side < 2; ++side) {
      const Eigen::Vector3d hip = X.row(a.thigh[side]).transpose(), knee = X.row(a.shin[side]).transpose(),
                            ankle = X.row(a.foot[side]).transpose();
      const double angle = std::acos(std::clamp((knee - hip).normalized().dot((ankle - knee).normalized()), -1.0, 1.0));
      if (angle < 0.5) continue;
      ++out.bent;
      // The body bends its knees toward +Z at rest.
      const Eigen::Vector3d front = G[static_cast<std::size_t>(a.thigh[side])] * Eigen::Vector3d::UnitZ();
      out.knees_forward += front.dot((knee - 0.5 * (hip + ankle)).normalized()) > 0.3;
    }
  }
  out.upright /= n;
  out.grounded /= n;
  out.sides /= n;
  if (out.bent) out.knees_forward /= out.bent;
  return out;
}

std::vector<fs::path> shared_clips(const fs::path& data) {
  std::vector<fs::path> clips;
  for (const char* folder : {"cmu", "cmu-cc"}) {
    for (const auto& e : fs::directory_iterator(data / "mocap" / folder)) {
      if (e.path().extension() == ".bvh") clips.push_back(e.path());
    }
  }
  std::sort(clips.begin(), clips.end());
  return clips;
}

void expect_plausible(const BodyModel& b, const std::vector<fs::path>& clips) {
  ASSERT_EQ(clips.size(), 66u) << "the shared data's README lists 5 clips in mocap/cmu and 61 in mocap/cmu-cc";
  const JointPositions P = b.joints(Eigen::VectorXd());
  for (const auto& clip : clips) {
    SCOPED_TRACE(clip.string());
    MotionSourceOptions options;
    options.fps = 10;
    const Motion m = load_motion(clip.string(), b, options);
    const Plausibility p = judge(b.skeleton(), P, body_poses(m, b, Eigen::VectorXd()));
    // Climbing, sitting and lying down lower the first two: 001_08 climbs a playground frame
    // and is off the floor for about two thirds of its frames.
    EXPECT_GT(p.upright, 0.5);
    EXPECT_GT(p.grounded, 0.25);
    EXPECT_GT(p.sides, 0.8);
    if (p.bent >= 10) {
      EXPECT_GT(p.knees_forward, 0.8) << p.bent << " bent knees";
    }
  }
}

TEST(RandomMotion, IsSeededSmoothAndPlausibleOnAnyBody) {
  ClipOptions o;
  o.seconds = 8;
  const Motion a = random_motion(7, o), b = random_motion(7, o), c = random_motion(8, o);
  o.seconds = 4;
  const Motion shorter = random_motion(7, o);
  ASSERT_EQ(a.num_frames(), 240);
  double max_step = 0, differs = 0;
  for (int t = 0; t < a.num_frames(); ++t) {
    for (int j = 0; j < a.skeleton.size(); ++j) {
      EXPECT_EQ(a.frames[t].rotations[j].coeffs(), b.frames[t].rotations[j].coeffs());
      differs = std::max(differs, a.frames[t].rotations[j].angularDistance(c.frames[t].rotations[j]));
      if (t < shorter.num_frames()) {
        EXPECT_EQ(a.frames[t].rotations[j].coeffs(), shorter.frames[t].rotations[j].coeffs());
      }
      if (t > 0) max_step = std::max(max_step, a.frames[t].rotations[j].angularDistance(a.frames[t - 1].rotations[j]));
    }
  }
  EXPECT_GT(differs, 0.3);     // another seed, another motion
  EXPECT_LT(max_step, 0.25);   // radians per frame at 30 fps: no jumps
  EXPECT_EQ(*random_motion_seed("random:42"), 42u);
  EXPECT_EQ(*random_motion_seed("random"), 0u);
  EXPECT_FALSE(random_motion_seed("walk"));
  expect_error<InvalidInput>([] { random_motion_seed("random:x1"); }, {"random:SEED"});
  // Issue 29, defect 29: the largest 64-bit seed was refused; one past it, or a sign, is not a seed.
  EXPECT_EQ(*random_motion_seed("random:18446744073709551615"), 18446744073709551615u);
  for (const char* bad : {"random:18446744073709551616", "random:-1", "random:+1", "random:", "random:1 "}) {
    expect_error<InvalidInput>([&] { random_motion_seed(bad); }, {"random:SEED"});
  }
  // The SMPL template's rotations retarget onto the procedural body.
  const JointPositions P = body().joints(Eigen::VectorXd());
  const Plausibility p = judge(body().skeleton(), P, body_poses(a, body(), Eigen::VectorXd()));
  EXPECT_GT(p.upright, 0.9);
  EXPECT_GT(p.grounded, 0.9);
  EXPECT_GT(p.sides, 0.9);
  EXPECT_GT(p.bent, 10);
  EXPECT_GT(p.knees_forward, 0.9);
}

TEST(Retarget, EverySharedClipMovesTheProceduralBodyPlausiblyWithoutAMap) {
  TSTN_REQUIRE_SHARED_DATA(data);
  expect_plausible(body(), shared_clips(data));
}

TEST(Retarget, EverySharedClipMovesTheMakeHumanBodyPlausiblyWithoutAMap) {
  TSTN_REQUIRE_SHARED_DATA(data);
  const MakeHumanBody makehuman(data / "makehuman");
  expect_plausible(makehuman, shared_clips(data));
}

// Issue 31, item 9: procedural clips ran on the procedural body alone. On MakeHuman each comes on
// the procedural skeleton and is retargeted: the limbs point where the clip's limbs point, frame by
// frame, and the body moves plausibly.
TEST(Retarget, ProceduralClipsDriveTheMakeHumanBodyLimbForLimb) {
  TSTN_REQUIRE_SHARED_DATA(data);
  const MakeHumanBody makehuman(data / "makehuman");
  const JointPositions P = makehuman.joints(Eigen::VectorXd());
  const SkeletonAnchors to = find_anchors(makehuman.skeleton()), from = find_anchors(procedural_skeleton());
  EXPECT_LT((procedural_rest_joints() - body().joints(Eigen::VectorXd())).cwiseAbs().maxCoeff(), 1e-12);
  for (const std::string& name : procedural_clip_names()) {
    SCOPED_TRACE(name);
    const Motion clip = load_motion(name, makehuman);
    ASSERT_EQ(clip.skeleton.names, procedural_skeleton().names);
    const std::vector<Pose> poses = body_poses(clip, makehuman, Eigen::VectorXd());
    ASSERT_EQ(poses.size(), clip.frames.size());
    // How far the root rises or sinks from its first frame, in leg lengths (hip to ankle): a jump
    // rises as high for a body of longer legs.
    auto leg = [](const JointPositions& rest, const SkeletonAnchors& s) {
      return (rest.row(s.thigh[0]) - rest.row(s.foot[0])).norm();
    };
    const JointPositions clip_rest = clip.rest_joints();
    const JointPositions a0 = posed_joints(clip.skeleton, clip_rest, clip.frames[0]);
    const JointPositions b0 = posed_joints(makehuman.skeleton(), P, poses[0]);
    double worst = 0.0, rise = 0.0;
    for (std::size_t t = 0; t < poses.size(); ++t) {
      const JointPositions a = posed_joints(clip.skeleton, clip_rest, clip.frames[t]);
      const JointPositions b = posed_joints(makehuman.skeleton(), P, poses[t]);
      rise = std::max(rise, std::abs((a(from.root, 1) - a0(from.root, 1)) / leg(clip_rest, from) -
                                     (b(to.root, 1) - b0(to.root, 1)) / leg(P, to)));
      for (int side = 0; side < 2; ++side) {
        const std::pair<int, int> bones[][2] = {{{from.thigh[side], from.shin[side]}, {to.thigh[side], to.shin[side]}},
                                                {{from.shin[side], from.foot[side]}, {to.shin[side], to.foot[side]}},
                                                {{from.upper_arm[side], from.forearm[side]}, {to.upper_arm[side], to.forearm[side]}},
                                                {{from.forearm[side], from.hand[side]}, {to.forearm[side], to.hand[side]}}};
        for (const auto& bone : bones) {
          const Eigen::Vector3d u = (a.row(bone[0].second) - a.row(bone[0].first)).normalized();
          const Eigen::Vector3d v = (b.row(bone[1].second) - b.row(bone[1].first)).normalized();
          worst = std::max(worst, std::acos(std::clamp(u.dot(v), -1.0, 1.0)) * 180.0 / M_PI);
        }
      }
    }
    EXPECT_LT(worst, 0.1) << "degrees between a limb of the clip and the body's";
    EXPECT_LT(rise, 0.005) << "leg lengths between the clip's rise and the body's";
    const Plausibility p = judge(makehuman.skeleton(), P, poses);
    EXPECT_GT(p.upright, 0.9);
    EXPECT_GT(p.sides, 0.9);
  }
}

}  // namespace
}  // namespace tstn::geometry
