// "A motion" as commands take it: a motion to pose on a body, or a mesh sequence read as it is.
#include <gtest/gtest.h>

#include <filesystem>

#include "npz_writer.h"
#include "test_support.h"
#include "tstn/geometry/bodies/procedural_body.h"
#include "tstn/geometry/io/sequence_io.h"
#include "tstn/geometry/mesh/primitives.h"
#include "tstn/geometry/motion/motion_source.h"

namespace tstn::geometry {
namespace {

using test::TempDir;

const ProceduralBody& small_body() {
  static const ProceduralBody b(ProceduralBodyOptions{600});
  return b;
}

TEST(MotionSequence, AClipIsPosedOnTheBodyAsLoadMotionAndAnimateDo) {
  Eigen::VectorXd beta = Eigen::VectorXd::Zero(ProceduralBody::kNumParameters);
  beta(ProceduralBody::kGirth) = 0.5;
  MotionSourceOptions o;
  o.seconds = 0.5;
  o.max_frames = 6;
  int asked = 0;
  const MeshSequence posed = load_motion_sequence("wave", [&]() -> const BodyModel& {
    ++asked;
    return small_body();
  }, beta, o);
  EXPECT_EQ(asked, 1);
  const Motion m = load_motion("wave", small_body(), o);
  const MeshSequence expected = animate(small_body(), beta, body_poses(m, small_body(), beta), o.fps);
  ASSERT_EQ(posed.num_frames(), 6);
  for (std::size_t t = 0; t < posed.frames.size(); ++t) EXPECT_EQ(posed.frames[t], expected.frames[t]) << t;
  EXPECT_EQ(posed.F, small_body().faces());
  EXPECT_TRUE(is_motion_to_pose("walk"));
  EXPECT_TRUE(is_motion_to_pose("no/such/file.bvh"));
  EXPECT_TRUE(is_motion_to_pose("motion.npz"));
}

TEST(MotionSequence, AMeshSequenceIsReadWithoutABody) {
  TempDir dir;
  MeshSequence s;
  s.F = make_icosphere(1).F;
  for (int t = 0; t < 3; ++t) s.frames.push_back(make_icosphere(1).V * (1.0 + 0.1 * t));
  write_sequence((dir / "seq").string(), s);
  const auto no_body = []() -> const BodyModel& { throw InvalidInput("no body should be needed"); };
  for (const std::string& source : {(dir / "seq").string(), (dir / "seq" / "frame_%04d.ply").string()}) {
    EXPECT_FALSE(is_motion_to_pose(source)) << source;
    const MeshSequence back = load_motion_sequence(source, no_body, Eigen::VectorXd());
    ASSERT_EQ(back.num_frames(), 3) << source;
    EXPECT_EQ(back.frames[2], s.frames[2]);
  }
  // An .npz with vertices and faces is a mesh sequence too, read as float32; one without faces is
  // a motion (AMASS files may carry vertices).
  const std::string npz = (dir / "seq.npz").string();
  write_sequence(npz, s);
  EXPECT_FALSE(is_motion_to_pose(npz));
  const MeshSequence from_npz = load_motion_sequence(npz, no_body, Eigen::VectorXd());
  ASSERT_EQ(from_npz.num_frames(), 3);
  EXPECT_EQ(from_npz.frames[2], s.frames[2].cast<float>().cast<double>());
  test::write_npz(dir / "amass.npz", {{"poses", {1, 72}, std::vector<double>(72, 0.0)},
                                      {"vertices", {1, 3, 3}, std::vector<double>(9, 0.0)}}, false);
  EXPECT_TRUE(is_motion_to_pose((dir / "amass.npz").string()));
  // A list file names a sequence even before it exists; reading it then says what is missing.
  EXPECT_FALSE(is_motion_to_pose((dir / "frames.txt").string()));
  EXPECT_THROW(load_motion_sequence((dir / "frames.txt").string(), no_body, Eigen::VectorXd()), IoError);
}

}  // namespace
}  // namespace tstn::geometry
