#include <gtest/gtest.h>

#include <torch/torch.h>

#include <Eigen/Geometry>
#include <cmath>
#include <functional>

#include "network_fixtures.h"
#include "test_support.h"
#include "tstn/geometry/core/error.h"
#include "tstn/geometry/mesh/primitives.h"
#include "tstn/network/inference/inference.h"
#include "tstn/network/model/skinning_rig.h"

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

// The icosphere moving: frame t scaled, bent and carried away from the origin.
geometry::MeshSequence wandering_sphere(int frames) {
  const geometry::Mesh base = geometry::make_icosphere(1, 0.5);
  geometry::MeshSequence motion;
  motion.F = base.F;
  for (int t = 0; t < frames; ++t) {
    geometry::Vertices V = base.V * (1.0 + 0.07 * t);
    V.col(0) += 0.2 * std::sin(0.7 * t) * V.col(1).array().square().matrix();
    V.rowwise() += Eigen::RowVector3d(0.3 * t, -0.1 * t, 0.05 * t * t);
    motion.push_back(V);
  }
  return motion;
}

// Issue 30: what transfer_sequence computes, from outside it. On one window the answer is the
// generator's forward on the frames each moved to its centroid and the centred identity, with
// each frame's centroid added back.
TEST(Inference, OneWindowIsTheForwardOnCentredFramesWithTheCentroidsRestored) {
  torch::manual_seed(11);
  NetworkOptions o = tiny(4);
  o.num_vertices = 42;
  Generator g(o);
  g->eval();
  const geometry::MeshSequence motion = wandering_sphere(4);
  geometry::Vertices identity = geometry::make_icosphere(1, 0.5).V;
  identity.col(1) *= 1.4;
  identity.rowwise() += Eigen::RowVector3d(2, 0, -1);
  std::vector<Eigen::RowVector3d> centroids;
  std::vector<torch::Tensor> centred;
  for (int t = 0; t < 4; ++t) {
    centroids.push_back(motion.frames[static_cast<std::size_t>(t)].colwise().mean());
    centred.push_back(to_tensor(geometry::Vertices(motion.frames[static_cast<std::size_t>(t)].rowwise() - centroids.back())));
  }
  const geometry::Vertices id_centred = identity.rowwise() - identity.colwise().mean();
  torch::Tensor expected;
  {
    torch::NoGradGuard no_grad;
    expected = g->forward(torch::stack(centred).unsqueeze(0), to_tensor(id_centred).unsqueeze(0))[0];
  }
  const auto out = transfer_sequence(g, identity, motion);
  ASSERT_EQ(out.num_frames(), 4);
  for (int t = 0; t < 4; ++t) {
    const geometry::Vertices want =
        network::to_vertices(expected[t]).rowwise() + centroids[static_cast<std::size_t>(t)];
    EXPECT_LT((out.frames[static_cast<std::size_t>(t)] - want).cwiseAbs().maxCoeff(), 1e-5) << t;
  }
}

// A translation of each motion frame moves that output frame by the same translation, over
// overlapping windows too; moving the identity changes nothing.
TEST(Inference, TranslatingTheMotionFramesTranslatesTheOutputFrames) {
  torch::manual_seed(12);
  NetworkOptions o = tiny(4);
  o.num_vertices = 42;
  Generator g(o);
  const geometry::MeshSequence motion = wandering_sphere(11);
  geometry::MeshSequence moved = motion;
  std::vector<Eigen::RowVector3d> shifts;
  for (int t = 0; t < 11; ++t) {
    shifts.emplace_back(1.5 * std::cos(t), -0.4 * t, 0.9);
    moved.frames[static_cast<std::size_t>(t)].rowwise() += shifts.back();
  }
  const geometry::Vertices identity = geometry::make_icosphere(1, 0.5).V;
  const geometry::Vertices identity_moved = identity.rowwise() + Eigen::RowVector3d(-3, 4, 0.5);
  const auto a = transfer_sequence(g, identity, motion), b = transfer_sequence(g, identity_moved, moved);
  ASSERT_EQ(b.num_frames(), 11);
  double moved_by = 0;
  for (int t = 0; t < 11; ++t) {
    const geometry::Vertices back = b.frames[static_cast<std::size_t>(t)].rowwise() - shifts[static_cast<std::size_t>(t)];
    EXPECT_LT((back - a.frames[static_cast<std::size_t>(t)]).cwiseAbs().maxCoeff(), 1e-5) << t;
    moved_by = std::max(moved_by, (b.frames[static_cast<std::size_t>(t)] - a.frames[static_cast<std::size_t>(t)]).cwiseAbs().maxCoeff());
  }
  EXPECT_GT(moved_by, 1.0);  // the shifts reached the output
}

// An untrained generator without a temporal encoder on the 42-vertex icosphere, seeded.
Generator frame_independent(std::uint64_t seed) {
  torch::manual_seed(seed);
  NetworkOptions o = tiny();
  o.temporal = Temporal::kNone;
  o.num_vertices = 42;
  return Generator(o);
}

// The icosphere's frames, frame t scaled by scale(t).
geometry::MeshSequence scaled_sphere(const geometry::Mesh& base, int frames, const std::function<double(int)>& scale) {
  geometry::MeshSequence motion;
  motion.F = base.F;
  for (int t = 0; t < frames; ++t) motion.push_back(base.V * scale(t));
  return motion;
}

TEST(Inference, FrameIndependentModelsGiveTheSameAnswerForAnyStride) {
  Generator g = frame_independent(5);
  const geometry::Mesh base = geometry::make_icosphere(1, 0.5);
  const geometry::MeshSequence motion = scaled_sphere(base, 9, [](int t) { return 1.0 + 0.1 * std::sin(t); });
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

// The correction's smoothing keeps what a low-pass filter must keep and removes frame-to-frame
// jitter; the pose's own motion passes through untouched, however fast.
TEST(Inference, SmoothingTheCorrectionKeepsThePoseAndRemovesJitter) {
  const int64_t F = 30, N = 5;
  const torch::Tensor t = torch::arange(F, torch::kFloat32).reshape({F, 1, 1});
  // A fast pose (a jump of 1 m a frame) and a correction that is constant, then one that is linear.
  const torch::Tensor pose = (t * t).expand({F, N, 3}) + torch::rand({F, N, 3});
  const torch::Tensor constant = torch::rand({1, N, 3}).expand({F, N, 3});
  EXPECT_TRUE(torch::allclose(smooth_correction(pose, pose, 3.0), pose, 0, 1e-4));
  EXPECT_TRUE(torch::allclose(smooth_correction(pose + constant, pose, 2.0), pose + constant, 1e-5, 1e-4));
  const torch::Tensor linear = 0.01f * t.expand({F, N, 3});
  const torch::Tensor smoothed = smooth_correction(pose + linear, pose, 2.0) - pose;
  // A symmetric kernel keeps a line wherever it is whole (3 sigma = 6 frames from either end).
  EXPECT_TRUE(torch::allclose(smoothed.slice(0, 6, F - 6), linear.slice(0, 6, F - 6), 0, 1e-4));
  // Jitter of +-1 cm from frame to frame: a sigma of 2 frames leaves almost none of it.
  const torch::Tensor jitter = 0.01f * (1 - 2 * torch::remainder(t, 2)).expand({F, N, 3});
  const torch::Tensor left = smooth_correction(pose + jitter, pose, 2.0) - pose;
  EXPECT_LT(left.slice(0, 6, F - 6).abs().max().item<float>(), 1e-4);
  EXPECT_LT(left.abs().max().item<float>(), 0.01 * 0.5);  // at the ends too, though less so
  EXPECT_TRUE(torch::equal(smooth_correction(pose + jitter, pose, 0.0), pose + jitter));
  expect_error<InvalidInput>([&] { smooth_correction(pose, pose, -1.0); }, {"0 or more", "-1"});
  expect_error<InvalidInput>([&] { smooth_correction(pose, pose, std::nan("")); }, {"0 or more"});
  // Issue 29, defect 22: a sigma of 1e-300 gave NaN frames, and 1e308 an undefined cast.
  EXPECT_TRUE(torch::equal(smooth_correction(pose + jitter, pose, 1e-300), pose + jitter));
  const torch::Tensor flat = smooth_correction(pose + jitter, pose, 1e308) - pose;
  EXPECT_TRUE(torch::isfinite(flat).all().item<bool>());
  EXPECT_LT(flat.abs().max().item<float>(), 0.01 * 0.1);  // every frame equally: the mean correction
}

// Issue 29, defect 22: --stride 2 on a one-frame model left every other frame without a window (NaN).
TEST(Inference, AStrideBeyondTheWindowIsRefused) {
  torch::manual_seed(1);
  NetworkOptions single = tiny(1);
  single.temporal = Temporal::kNone;
  single.num_vertices = 42;
  Generator g(single);
  const geometry::Mesh base = geometry::make_icosphere(1, 0.5);
  const geometry::MeshSequence motion = scaled_sphere(base, 6, [](int t) { return 1.0 + 0.1 * t; });
  InferenceOptions o;
  for (int stride : {2, 2147483647}) {
    o.stride = stride;
    expect_error<InvalidInput>([&] { transfer_sequence(g, base.V, motion, o); }, {"stride", "window of 1"});
  }
  o.stride = 1;
  const auto out = transfer_sequence(g, base.V, motion, o);
  for (const auto& V : out.frames) EXPECT_TRUE(V.allFinite());
}

// Through transfer_sequence, on a pose that jumps every frame: smoothed, the output moves as the pose
// does and the correction hardly at all; a negative sigma, and an identity of another vertex count
// for a pooled model, are refused by name.
TEST(Inference, SmoothingInTransferSequence) {
  Generator g = frame_independent(7);
  const geometry::Mesh base = geometry::make_icosphere(1, 0.5);
  const geometry::MeshSequence motion = scaled_sphere(base, 20, [](int t) { return 1.0 + 0.2 * (t % 2); });
  InferenceOptions raw, smooth;
  smooth.smoothing = 2.0;
  const auto x = transfer_sequence(g, base.V, motion, raw), y = transfer_sequence(g, base.V, motion, smooth);
  ASSERT_EQ(y.num_frames(), 20);
  // The untrained network's correction flips with the pose; smoothed, it is nearly the same every
  // frame, so the output's frame-to-frame change is the pose's own, plus little.
  double raw_gap = 0, smooth_gap = 0;
  for (int t = 8; t < 12; ++t) {
    const geometry::Vertices pose_step = motion.frames[t + 1] - motion.frames[t];
    raw_gap = std::max(raw_gap, (x.frames[t + 1] - x.frames[t] - pose_step).cwiseAbs().maxCoeff());
    smooth_gap = std::max(smooth_gap, (y.frames[t + 1] - y.frames[t] - pose_step).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(smooth_gap, 0.1 * raw_gap) << smooth_gap << " vs " << raw_gap;
  smooth.smoothing = -0.5;
  expect_error<InvalidInput>([&] { transfer_sequence(g, base.V, motion, smooth); }, {"smoothing", "0 or more"});
  // A model that takes other topologies: smoothing is per vertex, so it needs the motion's count.
  NetworkOptions any = tiny();
  any.pose_pool = PosePool::kMax;
  any.temporal = Temporal::kPointwise;
  any.pooled_discriminator = true;
  Generator h(any);
  smooth.smoothing = 2.0;
  const geometry::Vertices other = geometry::make_icosphere(0, 0.5).V;
  EXPECT_EQ(transfer_sequence(h, other, motion, raw).num_vertices(), 12);
  expect_error<InvalidInput>([&] { transfer_sequence(h, other, motion, smooth); }, {"12", "42", "smoothing at 0"});
}

// A carry_source model (the shipped ones): by default every window is given one estimate of the
// source's rest, from the whole motion centred; SourceRestEstimate::kFrame gives each frame its own,
// as in training. On one window each is the generator's forward with that rest, placed on the
// source's centroid, plus (for the one estimate) the identity's rest centroid minus the estimate's.
TEST(Inference, CarrySourceModelsTakeOneRestEstimateFromTheWholeMotion) {
  Generator g = test::carry_source_generator(3);
  const SkinningRig rig = test::ring_rig(24);
  geometry::MeshSequence motion;
  motion.F = geometry::Faces(1, 3);
  motion.F.row(0) << 0, 1, 2;
  std::vector<torch::Tensor> centred;
  for (int t = 0; t < 3; ++t) {
    // The rest moved along the shape basis, by a little more each frame (as soft tissue would),
    // each part turned on its own, the whole carried.
    geometry::Vertices V = rig.template_rest;
    V(0, 0) += 0.03 + 0.01 * t;
    V(1, 0) -= 0.02;
    for (int p = 0; p < 3; ++p) {
      const Eigen::Matrix3d R = Eigen::AngleAxisd(0.2 * t + 0.3 * p, Eigen::Vector3d(0.3, 1.0, 0.2 * p).normalized())
                                    .toRotationMatrix();
      V.middleRows(24 * p, 24) = (V.middleRows(24 * p, 24) * R.transpose()).eval();
    }
    V.rowwise() += Eigen::RowVector3d(0.5 * t, -0.1, 0.2);
    motion.push_back(V);
    centred.push_back(to_tensor(geometry::Vertices(V.rowwise() - V.colwise().mean())));
  }
  const geometry::Vertices identity = rig.template_rest * 1.1;
  const auto id = to_tensor(geometry::Vertices(identity.rowwise() - identity.colwise().mean())).unsqueeze(0);
  const auto window = torch::stack(centred).unsqueeze(0);
  torch::Tensor with_estimate, per_frame;
  Eigen::RowVector3d estimate_offset;
  {
    torch::NoGradGuard no_grad;
    const auto estimate = g->estimate_source_rest(window[0]);
    estimate_offset = identity.colwise().mean() - to_vertices(estimate).colwise().mean();
    with_estimate = g->forward(window, id, estimate.unsqueeze(0))[0];
    per_frame = g->forward(window, id)[0];
  }
  InferenceOptions frame_options;
  frame_options.source_rest = SourceRestEstimate::kFrame;
  const auto by_sequence = transfer_sequence(g, identity, motion), by_frame = transfer_sequence(g, identity, motion, frame_options);
  ASSERT_EQ(by_sequence.num_frames(), 3);
  double apart = 0;
  for (int t = 0; t < 3; ++t) {
    const auto k = static_cast<std::size_t>(t);
    const Eigen::RowVector3d centroid = motion.frames[k].colwise().mean();
    EXPECT_LT((by_sequence.frames[k].rowwise() - (centroid + estimate_offset) - to_vertices(with_estimate[t])).cwiseAbs().maxCoeff(), 1e-5) << t;
    EXPECT_LT((by_frame.frames[k].rowwise() - centroid - to_vertices(per_frame[t])).cwiseAbs().maxCoeff(), 1e-5) << t;
    apart = std::max(apart, (by_sequence.frames[k] - by_frame.frames[k]).cwiseAbs().maxCoeff());
  }
  EXPECT_GT(apart, 1e-4);  // the frames' shapes differ, so the two estimates do

  // A given rest (InferenceOptions::given_source_rest) replaces both estimates; where it lies moves
  // the result by the identity's rest centroid minus the rest's, as deformation transfer places its
  // result, and changes nothing else. One of the wrong vertex count is refused, naming both counts.
  geometry::Vertices given = rig.template_rest;
  given(0, 0) += 0.05;
  torch::Tensor with_given;
  {
    torch::NoGradGuard no_grad;
    with_given = g->forward(window, id, to_tensor(geometry::Vertices(given.rowwise() - given.colwise().mean())).unsqueeze(0))[0];
  }
  InferenceOptions given_options;
  given_options.given_source_rest = given.rowwise() + Eigen::RowVector3d(3.0, -1.0, 2.0);
  given_options.source_rest = SourceRestEstimate::kFrame;  // ignored: the rest is given
  const auto by_given = transfer_sequence(g, identity, motion, given_options);
  double from_estimate = 0;
  for (int t = 0; t < 3; ++t) {
    const auto k = static_cast<std::size_t>(t);
    const Eigen::RowVector3d centroid = motion.frames[k].colwise().mean() + identity.colwise().mean() -
                                        given_options.given_source_rest.colwise().mean();
    EXPECT_LT((by_given.frames[k].rowwise() - centroid - to_vertices(with_given[t])).cwiseAbs().maxCoeff(), 1e-5) << t;
    // The shapes differ, not only their placement.
    const geometry::Vertices a = by_given.frames[k].rowwise() - by_given.frames[k].colwise().mean();
    const geometry::Vertices c = by_sequence.frames[k].rowwise() - by_sequence.frames[k].colwise().mean();
    from_estimate = std::max(from_estimate, (a - c).cwiseAbs().maxCoeff());
  }
  EXPECT_GT(from_estimate, 1e-4);
  given_options.given_source_rest = given.topRows(given.rows() - 1);
  expect_error<InvalidInput>([&] { transfer_sequence(g, identity, motion, given_options); },
                             {"source rest has " + std::to_string(given.rows() - 1) + " vertices",
                              "motion " + std::to_string(given.rows())});
  given_options.given_source_rest = given;
  given_options.given_source_rest(2, 1) = std::nan("");
  expect_error<InvalidInput>([&] { transfer_sequence(g, identity, motion, given_options); }, {"NaN"});
  // A motion shorter than the window is padded with its last frame; the estimate is of its own
  // frames, not of the padding.
  geometry::MeshSequence two;
  two.F = motion.F;
  two.push_back(motion.frames[0]);
  two.push_back(motion.frames[1]);
  const auto padded = torch::stack({centred[0], centred[1], centred[1]}).unsqueeze(0);
  torch::Tensor own, with_padding;
  Eigen::RowVector3d own_offset;
  {
    torch::NoGradGuard no_grad;
    const auto estimate = g->estimate_source_rest(torch::stack({centred[0], centred[1]}));
    own_offset = identity.colwise().mean() - to_vertices(estimate).colwise().mean();
    own = g->forward(padded, id, estimate.unsqueeze(0))[0];
    with_padding = g->forward(padded, id, g->estimate_source_rest(padded[0]).unsqueeze(0))[0];
  }
  const auto short_out = transfer_sequence(g, identity, two);
  ASSERT_EQ(short_out.num_frames(), 2);
  for (int t = 0; t < 2; ++t) {
    const auto k = static_cast<std::size_t>(t);
    const Eigen::RowVector3d centroid = motion.frames[k].colwise().mean() + own_offset;
    EXPECT_LT((short_out.frames[k].rowwise() - centroid - to_vertices(own[t])).cwiseAbs().maxCoeff(), 1e-5) << t;
  }
  EXPECT_GT((own - with_padding).abs().max().item<float>(), 1e-4f);
}

}  // namespace
}  // namespace tstn::network
