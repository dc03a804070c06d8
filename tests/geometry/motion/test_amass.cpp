#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <random>

#include "npz_writer.h"
#include "tstn/geometry/motion/amass.h"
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
  // No rest skeleton without a body model: retargeting refuses with a way out.
  expect_error<InvalidInput>([&] { retarget(m, m.skeleton, JointPositions::Zero(24, 3), {}); }, {"no rest skeleton", "SMPL"});
  test::write_npz(dir / "b.npz", {{"poses", {T, 3 * J}, poses}, {"mocap_framerate", {}, {60.0}}}, false);
  expect_error<InvalidInput>([&] { read_amass(dir / "b.npz"); }, {"no key 'trans'", "poses, mocap_framerate"});
  test::write_npz(dir / "c.npz", {{"poses", {T, 3 * J}, poses}, {"trans", {T, 2}, std::vector<double>(10, 0.0)},
                                  {"mocap_framerate", {}, {60.0}}}, false);
  expect_error<InvalidInput>([&] { read_amass(dir / "c.npz"); }, {"'trans' has shape (5, 2), expected (5, 3)"});
}

}  // namespace
}  // namespace tstn::geometry
