#include <gtest/gtest.h>

#include "tstn/geometry/bodies/procedural_body.h"
#include "tstn/geometry/bodies/soft_tissue.h"
#include "tstn/geometry/motion/motion_source.h"
#include "tstn/geometry/motion/procedural_clips.h"
#include "test_support.h"

namespace tstn::geometry {
namespace {

const ProceduralBody& body() {
  static const ProceduralBody b(ProceduralBodyOptions{800});
  return b;
}

Eigen::VectorXd heavy() {
  Eigen::VectorXd beta = Eigen::VectorXd::Zero(10);
  beta(ProceduralBody::kGirth) = 1.0;
  beta(ProceduralBody::kBelly) = 2.0;
  return beta;
}

// A jump, then three seconds standing still in its last pose.
MeshSequence jump_then_rest() {
  ClipOptions clip;
  clip.seconds = 1.6;
  const Motion m = procedural_clip("jump", body().skeleton(), body().joints(heavy()), clip);
  std::vector<Pose> poses = m.frames;
  for (int k = 0; k < 90; ++k) poses.push_back(m.frames.back());
  return animate(body(), heavy(), poses, 30.0);
}

double max_offset(const MeshSequence& a, const MeshSequence& b, Eigen::Index t) {
  return (a.frames[static_cast<std::size_t>(t)] - b.frames[static_cast<std::size_t>(t)]).rowwise().norm().maxCoeff();
}

TEST(SoftTissue, StillSequenceStaysStill) {
  const Vertices rest = body().rest_vertices(heavy());
  MeshSequence still;
  still.F = body().faces();
  for (int t = 0; t < 20; ++t) still.push_back(rest);
  const MeshSequence out = simulate_soft_tissue(soft_tissue_model(body(), heavy()), still);
  for (const auto& V : out.frames) EXPECT_EQ(V, rest);
}

TEST(SoftTissue, LagsAndJigglesOnAJumpAndSettlesAtRest) {
  const MeshSequence skinned = jump_then_rest();
  const SoftTissueModel model = soft_tissue_model(body(), heavy());
  const MeshSequence dynamic = simulate_soft_tissue(model, skinned);
  double during = 0;
  for (Eigen::Index t = 0; t < 48; ++t) during = std::max(during, max_offset(skinned, dynamic, t));
  EXPECT_GT(during, 0.005);  // visible: more than 5 mm
  EXPECT_LE(during, model.max_offset);
  EXPECT_LT(max_offset(skinned, dynamic, skinned.num_frames() - 1), 1e-4);  // settled
  // The top of the head is bone: no secondary motion there.
  Eigen::Index top;
  body().rest_vertices(heavy()).col(1).maxCoeff(&top);
  EXPECT_EQ(model.gain(top), 0.0);
  // The belly's front moves the most.
  Eigen::Index most;
  model.gain.maxCoeff(&most);
  EXPECT_EQ(body().skeleton().names[static_cast<std::size_t>(body().part_labels()[static_cast<std::size_t>(most)])], "spine");
}

TEST(SoftTissue, SeededAndDeterministic) {
  const MeshSequence skinned = jump_then_rest();
  SoftTissueOptions a, b;
  b.seed = 7;
  const MeshSequence x = simulate_soft_tissue(soft_tissue_model(body(), heavy(), a), skinned);
  const MeshSequence y = simulate_soft_tissue(soft_tissue_model(body(), heavy(), a), skinned);
  const MeshSequence z = simulate_soft_tissue(soft_tissue_model(body(), heavy(), b), skinned);
  EXPECT_EQ(x.frames[30], y.frames[30]);
  EXPECT_NE(x.frames[30], z.frames[30]);
}

TEST(SoftTissue, MismatchedSequenceIsRefused) {
  MeshSequence other;
  other.push_back(Vertices::Zero(5, 3));
  EXPECT_THROW(simulate_soft_tissue(soft_tissue_model(body(), heavy()), other), InvalidInput);
  SoftTissueOptions bad;
  bad.substeps = 0;
  EXPECT_THROW(soft_tissue_model(body(), heavy(), bad), InvalidInput);
}

}  // namespace
}  // namespace tstn::geometry
