#include <gtest/gtest.h>

#include <torch/torch.h>

#include "network_fixtures.h"
#include "test_support.h"
#include "tstn/geometry/core/error.h"
#include "tstn/geometry/mesh/primitives.h"
#include "tstn/network/inference/inference.h"

namespace tstn::network {
namespace {

using test::expect_error;
using test::synthetic;
using test::tiny;

TEST(Inference, AnyLengthAndClearMismatches) {
  torch::manual_seed(4);
  const auto data = synthetic();
  NetworkOptions o = tiny();
  o.num_vertices = 42;
  Generator g(o);
  const geometry::Mesh base = geometry::make_icosphere(1, 0.5);
  for (int frames : {1, 3, 4, 11}) {
    geometry::MeshSequence motion;
    motion.F = base.F;
    for (int t = 0; t < frames; ++t) motion.push_back(base.V * (1.0 + 0.05 * t));
    const auto out = transfer_sequence(g, base.V, motion);
    EXPECT_EQ(out.num_frames(), frames);
    EXPECT_EQ(out.num_vertices(), 42);
    EXPECT_EQ(out.F, base.F);
  }
  geometry::MeshSequence wrong;
  wrong.F = geometry::make_icosphere(0).F;
  wrong.push_back(geometry::make_icosphere(0).V);
  expect_error<InvalidInput>([&] { transfer_sequence(g, base.V, wrong); }, {"12 vertices", "42"});
  geometry::MeshSequence flipped;
  flipped.F = base.F;
  std::swap(flipped.F(0, 1), flipped.F(0, 2));
  flipped.push_back(base.V);
  expect_error<InvalidInput>([&] { transfer_sequence(g, base.V, flipped, {}, &base.F); }, {"faces differ"});
}

TEST(Inference, FrameIndependentModelsGiveTheSameAnswerForAnyStride) {
  torch::manual_seed(5);
  NetworkOptions o = tiny();
  o.temporal = Temporal::kNone;
  o.num_vertices = 42;
  Generator g(o);
  const geometry::Mesh base = geometry::make_icosphere(1, 0.5);
  geometry::MeshSequence motion;
  motion.F = base.F;
  for (int t = 0; t < 9; ++t) motion.push_back(base.V * (1.0 + 0.1 * std::sin(t)));
  InferenceOptions a, b;
  a.stride = 1;
  b.stride = 4;
  const auto x = transfer_sequence(g, base.V, motion, a), y = transfer_sequence(g, base.V, motion, b);
  for (int t = 0; t < 9; ++t) EXPECT_LT((x.frames[t] - y.frames[t]).cwiseAbs().maxCoeff(), 1e-5) << t;
}

// Windows batched together give what they give one at a time (every norm is per window), and the
// automatic batch is one window on the CPU.
TEST(Inference, BatchingWindowsChangesNothingButTheCost) {
  torch::manual_seed(6);
  NetworkOptions o = tiny();
  o.num_vertices = 42;
  Generator g(o);
  const geometry::Mesh base = geometry::make_icosphere(1, 0.5);
  geometry::MeshSequence motion;
  motion.F = base.F;
  for (int t = 0; t < 13; ++t) motion.push_back(base.V * (1.0 + 0.1 * std::sin(0.5 * t)));
  InferenceOptions one, five;
  one.windows_per_batch = 1;
  five.windows_per_batch = 5;
  EXPECT_EQ(windows_per_batch(o, 42, InferenceOptions{}), 1);
  EXPECT_EQ(windows_per_batch(o, 42, five), 5);
  const auto x = transfer_sequence(g, base.V, motion, one), y = transfer_sequence(g, base.V, motion, five);
  ASSERT_EQ(x.num_frames(), 13);
  for (int t = 0; t < 13; ++t) EXPECT_LT((x.frames[t] - y.frames[t]).cwiseAbs().maxCoeff(), 1e-5) << t;
}

// Largest jump in velocity from one frame to the next at the given frames.
double velocity_jump(const geometry::MeshSequence& s, const std::vector<int>& at) {
  double worst = 0;
  for (int t : at) {
    const geometry::Vertices a = s.frames[t] - s.frames[t - 1], b = s.frames[t + 1] - s.frames[t];
    worst = std::max(worst, (b - a).rowwise().norm().maxCoeff());
  }
  return worst;
}

TEST(Inference, BlendingRemovesTheSeamsOfHardCuts) {
  torch::manual_seed(6);
  NetworkOptions o = tiny();
  o.num_vertices = 42;
  Generator g(o);  // untrained: each window's context changes its output, which makes seams show
  const geometry::Mesh base = geometry::make_icosphere(1, 0.5);
  geometry::MeshSequence motion;
  motion.F = base.F;
  for (int t = 0; t < 24; ++t) motion.push_back(base.V * (1.0 + 0.02 * t));  // smooth and slow
  InferenceOptions cut, blend;
  cut.stride = 4;  // windows side by side: frames 4, 8, ... start new windows
  blend.stride = 2;
  const std::vector<int> borders = {4, 8, 12, 16};
  const double hard = velocity_jump(transfer_sequence(g, base.V, motion, cut), borders);
  const double smooth = velocity_jump(transfer_sequence(g, base.V, motion, blend), borders);
  EXPECT_LT(smooth, 0.6 * hard) << smooth << " vs " << hard;
}

}  // namespace
}  // namespace tstn::network
