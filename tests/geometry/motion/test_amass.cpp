#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <random>

#include "npz_writer.h"
#include "tstn/geometry/bodies/linear_blend_skinning.h"
#include "tstn/geometry/bodies/procedural_body.h"
#include "tstn/geometry/motion/amass.h"
#include "tstn/geometry/motion/motion_source.h"
#include "tstn/geometry/motion/retarget.h"
#include "test_support.h"

namespace tstn::geometry {
namespace {

using test::expect_error;
using test::NpyOut;
using test::TempDir;

TEST(Amass, ReadsPosesTransAndRate) {
  TempDir dir;
  const int T = 5, J = 24;
  std::vector<double> poses(static_cast<std::size_t>(T * J * 3)), trans(static_cast<std::size_t>(T * 3));
  for (std::size_t i = 0; i < poses.size(); ++i) poses[i] = 0.01 * static_cast<double>(i % 17) - 0.05;
  for (std::size_t i = 0; i < trans.size(); ++i) trans[i] = 0.1 * static_cast<double>(i);
  test::write_npz(dir / "a.npz", {{"poses", {T, 3 * J}, poses}, {"trans", {T, 3}, trans},
                                  {"betas", {16}, std::vector<double>(16, 0.0)}, {"mocap_framerate", {}, {60.0}}}, true);
  const Motion m = read_amass(dir / "a.npz");
  EXPECT_EQ(m.num_frames(), T);
  EXPECT_EQ(m.fps, 60.0);
  EXPECT_EQ(m.skeleton.size(), 24);
  EXPECT_EQ(m.skeleton.names[16], "left_shoulder");
  const Eigen::Vector3d aa(poses[2 * 72 + 15], poses[2 * 72 + 16], poses[2 * 72 + 17]);  // joint 5, frame 2
  EXPECT_LT(m.frames[2].rotations[5].angularDistance(Eigen::Quaterniond(Eigen::AngleAxisd(aa.norm(), aa.normalized()))), 1e-12);
  // Z-up to Y-up: AMASS's +Z (up) becomes +Y.
  const Eigen::Vector3d t(trans[3], trans[4], trans[5]);
  EXPECT_LT((m.frames[1].translation - Eigen::Vector3d(t.x(), t.z(), -t.y())).norm(), 1e-12);
  // A trim reads only the frames it needs (one sixtieth of a second: the first frames and a margin
  // of two), and they are the untrimmed frames.
  AmassReadOptions first;
  first.max_seconds = 1.0 / 60.0;
  const Motion head = read_amass(dir / "a.npz", first);
  ASSERT_EQ(head.num_frames(), 3);
  for (int f = 0; f < 3; ++f) {
    EXPECT_EQ(head.frames[f].translation, m.frames[f].translation) << f;
    EXPECT_LT(head.frames[f].rotations[5].angularDistance(m.frames[f].rotations[5]), 1e-15) << f;
  }
  test::write_npz(dir / "b.npz", {{"poses", {T, 3 * J}, poses}, {"mocap_framerate", {}, {60.0}}}, false);
  expect_error<InvalidInput>([&] { read_amass(dir / "b.npz"); }, {"no key 'trans'", "poses, mocap_framerate"});
  test::write_npz(dir / "c.npz", {{"poses", {T, 3 * J}, poses}, {"trans", {T, 2}, std::vector<double>(10, 0.0)},
                                  {"mocap_framerate", {}, {60.0}}}, false);
  expect_error<InvalidInput>([&] { read_amass(dir / "c.npz"); }, {"'trans' has shape (5, 2), expected (5, 3)"});
}

// Without the SMPL model file the rotations alone drive another body: standing, a knee bent, and
// the root moved by the legs' ratio.
TEST(Amass, WithoutAModelTheRotationsDriveAnyBody) {
  TempDir dir;
  const int T = 3, J = 24;
  std::vector<double> poses(static_cast<std::size_t>(T * J * 3), 0.0), trans(static_cast<std::size_t>(T * 3), 0.0);
  for (int t = 0; t < T; ++t) poses[static_cast<std::size_t>(t * 72)] = M_PI / 2;  // SMPL's Y up stands in AMASS's Z up
  poses[static_cast<std::size_t>(72 + 3 * 4)] = 1.2;  // frame 1: the left knee bends
  trans[6] = 1.0;                                      // frame 2: one metre along X
  test::write_npz(dir / "a.npz", {{"poses", {T, 3 * J}, poses}, {"trans", {T, 3}, trans}, {"mocap_framerate", {}, {30.0}}},
                  true);
  const ProceduralBody body(ProceduralBodyOptions{600});
  const JointPositions P = body.joints(Eigen::VectorXd());
  const std::vector<Pose> out = body_poses(read_amass(dir / "a.npz"), body, Eigen::VectorXd());
  ASSERT_EQ(out.size(), 3u);
  const Skeleton& s = body.skeleton();
  const JointPositions X0 = posed_joints(s, P, out[0]), X1 = posed_joints(s, P, out[1]), X2 = posed_joints(s, P, out[2]);
  const int head = s.find("head"), l_knee = s.find("l_knee"), l_ankle = s.find("l_ankle"), l_wrist = s.find("l_wrist"),
            l_shoulder = s.find("l_shoulder");
  EXPECT_GT(X0(head, 1) - X0(l_ankle, 1), 1.2);                     // upright
  EXPECT_NEAR(X0(l_wrist, 1), X0(l_shoulder, 1), 0.1);              // SMPL's rest is a T-pose
  EXPECT_GT(X0(l_wrist, 0), X0(l_shoulder, 0) + 0.3);               // the left arm on the left
  EXPECT_LT(X1(l_ankle, 2), X1(l_knee, 2) - 0.2);                   // the shin swings back
  EXPECT_NEAR(X1(l_ankle, 1) - X1(l_knee, 1), -(P(l_knee, 1) - P(l_ankle, 1)) * std::cos(1.2), 0.05);
  const double legs = ((P.row(l_knee) - P.row(s.find("l_hip"))).norm() + (P.row(l_ankle) - P.row(l_knee)).norm()) /
                      (0.381 + 0.401);  // the template's thigh and shin
  EXPECT_NEAR(X2(0, 0) - X0(0, 0), legs, 0.02);
  EXPECT_NEAR(X2(0, 2), X0(0, 2), 1e-9);
}

// Real mocap through the AMASS path: a CMU clip retargeted onto the SMPL template, written as an
// AMASS file (Z up, axis-angle) and read back without a model, drives the body as the clip itself
// does.
TEST(Amass, ACmuClipWrittenAsAmassDrivesTheBodyAsTheClipDoes) {
  TSTN_REQUIRE_SHARED_DATA(data);
  const ProceduralBody body(ProceduralBodyOptions{600});
  MotionSourceOptions options;
  options.fps = 15;
  const std::string clip = (data / "mocap" / "cmu" / "131_03.bvh").string();
  const Motion bvh = load_motion(clip, body, options);
  const Motion smpl = smpl_template_motion(24);
  const std::vector<Pose> on_smpl = retarget(bvh, smpl.skeleton, smpl.rest_joints(), {});
  const int T = static_cast<int>(on_smpl.size()), J = 24;
  const Eigen::Matrix3d to_z_up = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  std::vector<double> poses, trans;
  for (const Pose& p : on_smpl) {
    for (int j = 0; j < J; ++j) {
      Eigen::Quaterniond q = p.rotations[static_cast<std::size_t>(j)];
      if (j == 0) q = Eigen::Quaterniond(to_z_up) * q;
      const Eigen::AngleAxisd aa(q.normalized());
      for (int k = 0; k < 3; ++k) poses.push_back(aa.angle() * aa.axis()(k));
    }
    const Eigen::Vector3d t = to_z_up * p.translation;  // the template's pelvis is the origin
    trans.insert(trans.end(), {t.x(), t.y(), t.z()});
  }
  // The file is Z up by AMASS's own convention, checked without the reader: the root orientation
  // turns the template's up (+Y) to about +Z in every frame of a standing clip. Otherwise an axis
  // error in the reader could be cancelled by the same error here.
  for (int t = 0; t < T; ++t) {
    const Eigen::Vector3d aa(poses[static_cast<std::size_t>(t * 3 * J)], poses[static_cast<std::size_t>(t * 3 * J + 1)],
                             poses[static_cast<std::size_t>(t * 3 * J + 2)]);
    const Eigen::Vector3d up = Eigen::AngleAxisd(aa.norm(), aa.normalized()) * Eigen::Vector3d::UnitY();
    ASSERT_GT(up.z(), 0.8) << "frame " << t;
  }
  TempDir dir;
  test::write_npz(dir / "clip.npz", {{"poses", {T, 3 * J}, poses}, {"trans", {T, 3}, trans},
                                     {"mocap_framerate", {}, {15.0}}}, true);
  const std::vector<Pose> direct = body_poses(bvh, body, Eigen::VectorXd());
  const std::vector<Pose> through = body_poses(read_amass(dir / "clip.npz"), body, Eigen::VectorXd());
  ASSERT_EQ(direct.size(), through.size());
  const JointPositions P = body.joints(Eigen::VectorXd());
  double worst = 0;
  for (std::size_t t = 0; t < direct.size(); ++t) {
    worst = std::max(worst, (posed_joints(body.skeleton(), P, direct[t]) - posed_joints(body.skeleton(), P, through[t]))
                                .rowwise().norm().maxCoeff());
  }
  EXPECT_LT(worst, 0.05);  // metres, over every joint and frame of a hop
}

}  // namespace
}  // namespace tstn::geometry
