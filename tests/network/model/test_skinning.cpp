// The skinning layer of the structured generator: 6D rotations, linear blend skinning against a
// hand-posed chain, its gradient against finite differences, the per-part Kabsch estimate against
// known rotations, and an untrained skinned generator that is exactly its identity's rest posed.
#include <gtest/gtest.h>

#include <cmath>

#include <torch/torch.h>

#include "network_fixtures.h"
#include "test_support.h"
#include "tstn/geometry/core/error.h"
#include "tstn/network/model/modules.h"
#include "tstn/network/model/skinning.h"
#include "tstn/network/model/skinning_rig.h"
#include "tstn/network/model/source_rest.h"

namespace tstn::network {
namespace {

using test::carry_source_generator;
using test::expect_error;
using test::ring_rig;
using test::skinned_options;

torch::Tensor axis_angle(double x, double y, double z, torch::Dtype dtype = torch::kFloat64) {
  const double a = std::sqrt(x * x + y * y + z * z);
  if (a == 0) return torch::eye(3, dtype);
  const double k[3] = {x / a, y / a, z / a};
  auto K = torch::tensor({0.0, -k[2], k[1], k[2], 0.0, -k[0], -k[1], k[0], 0.0}, dtype).reshape({3, 3});
  return torch::eye(3, dtype) + std::sin(a) * K + (1 - std::cos(a)) * torch::matmul(K, K);
}

TEST(Rotation6d, RoundTripsRotationsAndOrthonormalisesAnything) {
  torch::manual_seed(3);
  const auto R = rotation_from_6d(torch::randn({50, 6}, torch::kFloat64));
  const auto I = torch::eye(3, torch::kFloat64).expand({50, 3, 3});
  EXPECT_LT((torch::matmul(R.transpose(1, 2), R) - I).abs().max().item<double>(), 1e-12);
  EXPECT_LT((torch::linalg_det(R) - 1).abs().max().item<double>(), 1e-12);
  EXPECT_LT((rotation_from_6d(rotation_to_6d(R)) - R).abs().max().item<double>(), 1e-12);
  const auto identity = rotation_from_6d(torch::tensor({1.0, 0.0, 0.0, 0.0, 1.0, 0.0}, torch::kFloat64));
  EXPECT_LT((identity - torch::eye(3, torch::kFloat64)).abs().max().item<double>(), 1e-15);
}

// A two-bone chain: joint 0 at the origin, joint 1 at (0, 1, 0); vertex 0 on bone 0, vertex 1 on
// bone 1, vertex 2 blended half and half.
struct Chain {
  torch::Tensor rest = torch::tensor({0.5, 0.2, 0.0, 0.0, 1.5, 0.3, 0.1, 1.0, 0.0}, torch::kFloat64).reshape({1, 3, 3});
  torch::Tensor joints = torch::tensor({0.0, 0.0, 0.0, 0.0, 1.0, 0.0}, torch::kFloat64).reshape({1, 2, 3});
  torch::Tensor weights = torch::tensor({1.0, 0.0, 0.0, 1.0, 0.5, 0.5}, torch::kFloat64).reshape({3, 2});
  std::vector<std::int64_t> parents{-1, 0};
};

TEST(SkinVertices, PosesAChainAsComposedRigidMotions) {
  Chain c;
  const auto R0 = axis_angle(0, 0, 0.7), R1 = axis_angle(0.4, 0, 0);
  const auto out = skin_vertices(c.rest, c.joints, torch::stack({R0, R1}).unsqueeze(0), c.weights, c.parents)[0];
  const auto v = c.rest[0];
  const auto j1 = c.joints[0][1];
  // Bone 0 turns about the root; bone 1 about its posed joint, by R0 R1.
  const auto on0 = torch::matmul(R0, v[0]);
  const auto posed_j1 = torch::matmul(R0, j1);
  const auto on1 = posed_j1 + torch::matmul(torch::matmul(R0, R1), v[1] - j1);
  const auto blended = 0.5 * torch::matmul(R0, v[2]) + 0.5 * (posed_j1 + torch::matmul(torch::matmul(R0, R1), v[2] - j1));
  EXPECT_LT((out[0] - on0).abs().max().item<double>(), 1e-12);
  EXPECT_LT((out[1] - on1).abs().max().item<double>(), 1e-12);
  EXPECT_LT((out[2] - blended).abs().max().item<double>(), 1e-12);
  // The identity pose gives the rest mesh.
  const auto rest = skin_vertices(c.rest, c.joints, torch::eye(3, torch::kFloat64).expand({1, 2, 3, 3}), c.weights, c.parents);
  EXPECT_LT((rest - c.rest).abs().max().item<double>(), 1e-15);
}

TEST(SkinVertices, GradientMatchesFiniteDifferences) {
  Chain c;
  torch::manual_seed(5);
  auto x = (torch::tensor({1.0, 0.0, 0.0, 0.0, 1.0, 0.0}, torch::kFloat64).repeat({1, 2, 1}) +
            0.3 * torch::randn({1, 2, 6}, torch::kFloat64)).requires_grad_(true);
  const auto probe = torch::randn({1, 3, 3}, torch::kFloat64);
  auto loss = [&](const torch::Tensor& six) {
    return (skin_vertices(c.rest, c.joints, rotation_from_6d(six), c.weights, c.parents) * probe).sum();
  };
  loss(x).backward();
  const auto analytic = x.grad().clone();
  const double h = 1e-6;
  torch::NoGradGuard no_grad;
  for (int64_t k = 0; k < 12; ++k) {
    auto plus = x.detach().clone(), minus = x.detach().clone();
    plus.view({-1})[k] += h;
    minus.view({-1})[k] -= h;
    const double numeric = (loss(plus).item<double>() - loss(minus).item<double>()) / (2 * h);
    EXPECT_NEAR(analytic.view({-1})[k].item<double>(), numeric, 1e-7) << "entry " << k;
  }
}

TEST(SkinVertices, RefusesParentsAfterTheirChildren) {
  Chain c;
  EXPECT_THROW(skin_vertices(c.rest, c.joints, torch::eye(3, torch::kFloat64).expand({1, 2, 3, 3}), c.weights, {1, -1}),
               InvalidInput);
  EXPECT_THROW(skin_vertices(c.rest, c.joints, torch::eye(3, torch::kFloat64).expand({1, 3, 3, 3}), c.weights, c.parents),
               InvalidInput);
}


TEST(PartRotations, RecoversEachPartsRotation) {
  const SkinningRig rig = ring_rig(24);
  const auto X = torch::from_blob(const_cast<double*>(rig.template_rest.data()), {72, 3}, torch::kFloat64).clone();
  const std::vector<torch::Tensor> G = {axis_angle(0.1, 0.5, 0.2), axis_angle(-0.8, 0.1, 0.0), axis_angle(0.2, 0.2, 1.4)};
  std::vector<torch::Tensor> posed;
  for (int p = 0; p < 3; ++p) {
    posed.push_back(torch::matmul(X.narrow(0, 24 * p, 24), G[p].t()) + torch::tensor({0.3 * p, 1.0, -0.2}, torch::kFloat64));
  }
  const auto Y = torch::cat(posed, 0).unsqueeze(0);
  const auto W = torch::from_blob(const_cast<double*>(Eigen::Matrix<double, -1, -1, Eigen::RowMajor>(rig.weights).data()),
                                  {72, 3}, torch::kFloat64).clone();
  const auto found = part_rotations(X, Y, W, {-1, 0, 1}, /*parent_share=*/0.0)[0];
  for (int p = 0; p < 3; ++p) EXPECT_LT((found[p] - G[p]).abs().max().item<double>(), 1e-7) << "part " << p;
  // Local rotations compose back to the global ones.
  const auto local = local_rotations(found.unsqueeze(0), {-1, 0, 1})[0];
  EXPECT_LT((torch::matmul(found[0], local[1]) - found[1]).abs().max().item<double>(), 1e-12);
}

TEST(PartRotations, APartWithoutWeightTakesItsParentsRotation) {
  const SkinningRig rig = ring_rig(24);
  const auto X = torch::from_blob(const_cast<double*>(rig.template_rest.data()), {72, 3}, torch::kFloat64).clone();
  const auto G = axis_angle(0.3, -0.6, 0.2);
  const auto Y = torch::matmul(X, G.t()).unsqueeze(0);
  auto W = torch::zeros({72, 3}, torch::kFloat64);
  W.narrow(0, 0, 48).select(1, 0).fill_(1.0);  // parts 0 and 1 both on joint 0; joint 2 has none
  W.narrow(0, 48, 24).select(1, 1).fill_(1.0);
  const auto found = part_rotations(X, Y, W, {-1, 0, 1})[0];
  EXPECT_LT((found[2] - G).abs().max().item<double>(), 1e-6);
}


TEST(SkinnedGenerator, UntrainedItPosesTheIdentitysRestByItsRotations) {
  torch::manual_seed(1);
  const SkinningRig rig = ring_rig(24);
  for (const Temporal temporal : {Temporal::kNone, Temporal::kPointwise}) {
    Generator g(skinned_options(72, 3, temporal, 2));
    g->set_rig(rig);
    const auto rest = torch::from_blob(const_cast<double*>(rig.template_rest.data()), {72, 3}, torch::kFloat64)
                          .to(torch::kFloat32);
    // The pose source: the whole template turned rigidly, one turn per frame; the identity: a
    // wider rest.
    const auto R0 = axis_angle(0.2, 0.9, 0.1, torch::kFloat32), R1 = axis_angle(-0.5, 0.3, 0.0, torch::kFloat32);
    auto pose = torch::stack({torch::matmul(rest, R0.t()), torch::matmul(rest, R1.t())}).unsqueeze(0);
    pose = pose - pose.mean(2, true);
    auto identity = rest * torch::tensor({1.2f, 1.0f, 1.1f});
    identity = (identity - identity.mean(0, true)).unsqueeze(0);
    const GeneratorOutput parts = g->forward_parts(pose, identity);
    // The residual starts at zero, and the output is the skinned identity, centred.
    EXPECT_EQ(parts.residual.abs().max().item<float>(), 0.0f);
    EXPECT_LT((parts.vertices - (parts.skinned - parts.skinned.mean(2, true))).abs().max().item<float>(), 1e-6);
    // The rotations start at the per-part estimate: here the whole body's turn, every local
    // rotation below the root the identity.
    const auto rot = parts.rotations[0];
    EXPECT_LT((rot[0][0] - R0).abs().max().item<float>(), 1e-4);
    EXPECT_LT((rot[1][0] - R1).abs().max().item<float>(), 1e-4);
    EXPECT_LT((rot.narrow(1, 1, 2) - torch::eye(3)).abs().max().item<float>(), 1e-4);
    // So the identity is turned as the source was.
    auto expected = torch::stack({torch::matmul(identity[0], R0.t()), torch::matmul(identity[0], R1.t())}).unsqueeze(0);
    expected = expected - expected.mean(2, true);
    EXPECT_LT((parts.vertices - expected).abs().max().item<float>(), 1e-4) << to_string(temporal);
  }
}

TEST(SkinnedGenerator, ResidualStaysWithinItsBoundAndGradientsReachTheHead) {
  torch::manual_seed(2);
  const SkinningRig rig = ring_rig(16);
  NetworkOptions o = skinned_options(48, 3, Temporal::kNone, 1);
  o.residual_bound = 0.01;
  Generator g(o);
  g->set_rig(rig);
  // A step of training moves the residual off zero; it can never pass the bound.
  torch::optim::Adam opt(g->parameters(), torch::optim::AdamOptions(0.5));
  const auto pose = torch::randn({2, 1, 48, 3}) * 0.2, identity = torch::randn({2, 48, 3}) * 0.2;
  std::vector<torch::Tensor> head_before;
  for (const auto& p : g->named_parameters()) {
    if (p.key().rfind("pose_head.", 0) == 0) head_before.push_back(p.value().detach().clone());
  }
  ASSERT_FALSE(head_before.empty());
  const auto start = g->forward_parts(pose, identity).rotations.detach().clone();
  for (int k = 0; k < 3; ++k) {
    opt.zero_grad();
    const auto out = g->forward(pose, identity);
    (out - torch::randn_like(out)).pow(2).sum().backward();
    opt.step();
  }
  const GeneratorOutput parts = g->forward_parts(pose, identity);
  // The head learnt: its parameters and the rotations it gives moved off their start.
  double moved = 0;
  std::size_t k = 0;
  for (const auto& p : g->named_parameters()) {
    if (p.key().rfind("pose_head.", 0) == 0) moved += (p.value() - head_before[k++]).abs().sum().item<double>();
  }
  EXPECT_GT(moved, 0.0);
  EXPECT_GT((parts.rotations - start).abs().max().item<float>(), 1e-3f);
  EXPECT_GT(parts.residual.abs().max().item<float>(), 0.0f);
  EXPECT_LE(parts.residual.abs().max().item<float>(), 0.01f + 1e-7f);
  const auto eye = torch::eye(3).expand_as(parts.rotations);
  EXPECT_LT((torch::matmul(parts.rotations.transpose(-1, -2), parts.rotations) - eye).abs().max().item<float>(), 1e-4);
}

TEST(SkinnedGenerator, RefusesAMissingOrMismatchedRig) {
  Generator g(skinned_options(72, 3, Temporal::kNone, 1));
  EXPECT_THROW(g->forward(torch::zeros({1, 1, 72, 3}), torch::zeros({1, 72, 3})), InvalidInput);
  SkinningRig rig = ring_rig(24);
  rig.parents = {-1, 0};
  EXPECT_THROW(g->set_rig(rig), InvalidInput);
  rig = ring_rig(24);
  rig.weights(5, 0) = 0.5;  // a row that no longer sums to 1
  EXPECT_THROW(g->set_rig(rig), InvalidInput);
  NetworkOptions o = skinned_options(72, 3, Temporal::kNone, 1);
  o.decoder = DecoderKind::kSpadain;
  EXPECT_THROW(o.validate(), InvalidInput);
  o = skinned_options(72, 0, Temporal::kNone, 1);
  EXPECT_THROW(o.validate(), InvalidInput);
}

TEST(SkinnedGenerator, CarrySourceNeedsItsShapeBasisAndThePoseEstimate) {
  NetworkOptions o = skinned_options(72, 3, Temporal::kNone, 1);
  o.carry_source = true;
  EXPECT_THROW(o.validate(), InvalidInput);  // no shape basis columns
  o.shape_components = 4;
  EXPECT_NO_THROW(o.validate());
  o.pose_estimate = false;
  EXPECT_THROW(o.validate(), InvalidInput);
  o.pose_estimate = true;
  o.carry_source = false;
  EXPECT_THROW(o.validate(), InvalidInput);  // shape_components without carry_source
  NetworkOptions plain;
  plain.carry_source = true;
  EXPECT_THROW(plain.validate(), InvalidInput);  // not skinned
  // Trained on the true rest: only with carry_source.
  o.shape_components = 0;
  o.given_source_rest = true;
  expect_error<InvalidInput>([&] { o.validate(); }, {"given_source_rest is for carry_source"});
  o.carry_source = true;
  o.shape_components = 4;
  EXPECT_NO_THROW(o.validate());
  o.given_source_rest = false;
  // A rig without a basis, or with another column count, is refused.
  o.carry_source = true;
  Generator g(o);
  SkinningRig rig = ring_rig(24);
  EXPECT_THROW(g->set_rig(rig), InvalidInput);
  rig.shape_basis = Eigen::MatrixXd::Zero(216, 4);
  EXPECT_THROW(g->set_rig(rig), InvalidInput);  // not orthonormal
  rig.shape_basis = Eigen::MatrixXd::Identity(216, 3);
  EXPECT_THROW(g->set_rig(rig), InvalidInput);  // 3 columns for 4
  rig.shape_basis = Eigen::MatrixXd::Identity(216, 4);
  EXPECT_NO_THROW(g->set_rig(rig));
  EXPECT_EQ(g->rig().shape_basis.cols(), 4);
}



// A shape of the ring rig with each part turned on its own by frame t's angles and the whole carried,
// centred on its centroid: [72, 3].
torch::Tensor ring_frame(const torch::Tensor& shape, int t) {
  std::vector<torch::Tensor> parts;
  for (int p = 0; p < 3; ++p) {
    const auto R = axis_angle(0.1 * t + 0.2 * p, 0.3 - 0.05 * t, 0.15 * p * t, torch::kFloat32);
    parts.push_back(torch::matmul(shape.narrow(0, 24 * p, 24), R.t()) + torch::tensor({0.02f * t, 0.4f * p, 0.0f}));
  }
  const auto frame = torch::cat(parts, 0);
  return frame - frame.mean(0, true);
}

TEST(SkinnedGenerator, CarrySourceTakesOneRestEstimateForTheWholeSequence) {
  const SkinningRig rig = ring_rig(24);
  const auto rest = torch::from_blob(const_cast<double*>(rig.template_rest.data()), {72, 3}, torch::kFloat64)
                        .to(torch::kFloat32);
  auto shape = rest.clone();
  shape[0][0] += 0.03f;
  shape[1][0] -= 0.02f;
  std::vector<torch::Tensor> frames;
  for (int t = 0; t < 9; ++t) frames.push_back(ring_frame(shape, t));
  const auto motion = torch::stack(frames);  // [9, 72, 3]
  const auto identity = ((rest - rest.mean(0, true)) * 1.1f).unsqueeze(0);
  {
    Generator g = carry_source_generator(1);
    torch::NoGradGuard no_grad;
    // The estimate from the whole motion is the shape that performs it, in the template's frame.
    const auto estimate = g->estimate_source_rest(motion);
    ASSERT_EQ(estimate.sizes(), (std::vector<int64_t>{72, 3}));
    EXPECT_LT((estimate - shape).abs().max().item<float>(), 1e-4f);
    // Up to 64 frames, every one counts: it is the shared fit over them all.
    const auto rig_rest = torch::from_blob(const_cast<double*>(rig.template_rest.data()), {72, 3}, torch::kFloat64)
                              .to(torch::kFloat32);
    const RigidPairs pairs = rigid_pairs(rig_rest, torch::eye(3).repeat_interleave(24, 0), 8);
    EXPECT_LT((estimate - fit_shared_rest_shape(motion, rig_rest, torch::eye(216).narrow(1, 0, 4), pairs)).abs().max().item<float>(),
              1e-6f);
    // On one frame it is that frame's own estimate, so the forward is unchanged.
    const auto one = motion.narrow(0, 4, 1).unsqueeze(0);  // [1, 1, 72, 3]
    const auto own = g->forward(one, identity);
    const auto given = g->forward(one, identity, g->estimate_source_rest(motion.narrow(0, 4, 1)).unsqueeze(0));
    EXPECT_LT((own - given).abs().max().item<float>(), 1e-5f);
    // A rest that is not the source's changes the answer: the given one is used.
    auto wrong = rest.clone();
    wrong.narrow(0, 0, 24).mul_(1.3f);
    EXPECT_GT((g->forward(one, identity, wrong.unsqueeze(0)) - own).abs().max().item<float>(), 1e-3f);
    // Refusals: a rest per window of another count or shape, frames of another vertex count, and a
    // generator without carry_source.
    EXPECT_THROW(g->forward(one, identity, torch::stack({shape, shape})), InvalidInput);
    EXPECT_THROW(g->forward(one, identity, shape), InvalidInput);
    EXPECT_THROW(g->estimate_source_rest(motion.narrow(1, 0, 70)), InvalidInput);
    EXPECT_THROW(g->estimate_source_rest(motion.narrow(0, 0, 0)), InvalidInput);
    Generator plain(skinned_options(72, 3, Temporal::kNone, 1));
    plain->set_rig(rig);
    EXPECT_THROW(plain->estimate_source_rest(motion), InvalidInput);
  }

}

}  // namespace
}  // namespace tstn::network
