// The carry_source generator's estimate of a posed frame's own rest: rigid pairs keep only pairs that
// no pose changes, and the Gauss-Newton fit recovers a shape of the basis from a frame whose parts
// were turned apart.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <torch/torch.h>

#include "tstn/geometry/core/error.h"
#include "tstn/network/model/source_rest.h"

namespace tstn::network {
namespace {

torch::Tensor turn(double x, double y, double z) {
  const double a = std::sqrt(x * x + y * y + z * z);
  const auto K = torch::tensor({0.0, -z / a, y / a, z / a, 0.0, -x / a, -y / a, x / a, 0.0}, torch::kFloat64).reshape({3, 3});
  return torch::eye(3, torch::kFloat64) + std::sin(a) * K + (1 - std::cos(a)) * torch::matmul(K, K);
}

// Two rigid parts: 60 points around (-1, 0, 0) on joint 0 and 60 around (1, 0, 0) on joint 1,
// the 20 nearest the middle blended half and half.
struct TwoParts {
  torch::Tensor rest, weights;
  TwoParts() {
    torch::manual_seed(4);
    auto a = torch::randn({60, 3}, torch::kFloat64) * 0.3 + torch::tensor({-1.0, 0.0, 0.0}, torch::kFloat64);
    auto b = torch::randn({60, 3}, torch::kFloat64) * 0.3 + torch::tensor({1.0, 0.0, 0.0}, torch::kFloat64);
    rest = torch::cat({a, b});
    weights = torch::zeros({120, 2}, torch::kFloat64);
    weights.narrow(0, 0, 60).select(1, 0).fill_(1.0);
    weights.narrow(0, 60, 60).select(1, 1).fill_(1.0);
    const auto middle = std::get<1>(rest.select(1, 0).abs().topk(20, 0, /*largest=*/false));
    weights.index_put_({middle}, torch::full({20, 2}, 0.5, torch::kFloat64));
  }
};

TEST(RigidPairs, KeepOnlyPairsWithinOneRigidPart) {
  const TwoParts p;
  const RigidPairs pairs = rigid_pairs(p.rest, p.weights, 6);
  ASSERT_EQ(pairs.index.sizes(), (std::vector<int64_t>{120, 6}));
  const auto w = p.weights.to(torch::kFloat32);
  int kept = 0;
  for (int64_t i = 0; i < 120; ++i) {
    for (int64_t q = 0; q < 6; ++q) {
      const int64_t k = pairs.index[i][q].item<int64_t>();
      EXPECT_NE(k, i);
      const bool same = torch::equal(w[i], w[k]) && w[i].max().item<float>() == 1.0f;
      EXPECT_EQ(pairs.weight[i][q].item<float>() == 1.0f, same) << i << " " << k;
      kept += same;
    }
  }
  EXPECT_GT(kept, 300);  // most neighbours share a part
  EXPECT_THROW(rigid_pairs(p.rest, p.weights, 120), InvalidInput);
}

// A basis of three directions, orthonormal and free of translation: the parts stretched along an
// axis each, about their own centres. [360, 3]
torch::Tensor stretch_basis(const TwoParts& p) {
  auto raw = torch::zeros({120, 3, 3}, torch::kFloat64);
  const auto a = p.rest.narrow(0, 0, 60), b = p.rest.narrow(0, 60, 60);
  raw.narrow(0, 0, 60).select(1, 1).select(1, 0).copy_(a.select(1, 1) - a.select(1, 1).mean());
  raw.narrow(0, 60, 60).select(1, 2).select(1, 1).copy_(b.select(1, 2) - b.select(1, 2).mean());
  raw.narrow(0, 60, 60).select(1, 0).select(1, 2).copy_(b.select(1, 0) - b.select(1, 0).mean());
  auto flat = raw.reshape({360, 3});
  for (int c = 0; c < 3; ++c) {
    auto column = flat.select(1, c).reshape({120, 3});
    column -= column.mean(0, true);
  }
  return std::get<0>(torch::linalg_qr(flat));
}

// `shape` with each part turned and moved on its own; the blended points between them belong to no
// rigid pair, so where they go does not matter.
torch::Tensor posed(const torch::Tensor& shape, const torch::Tensor& turn_a, const torch::Tensor& turn_b) {
  auto f = shape.clone();
  f.narrow(0, 0, 60).copy_(torch::matmul(shape.narrow(0, 0, 60), turn_a.t()) + 0.7);
  f.narrow(0, 60, 60).copy_(torch::matmul(shape.narrow(0, 60, 60), turn_b.t()) - 0.2);
  return f;
}

RigidPairs pairs_in_double(const TwoParts& p) {
  const RigidPairs pairs = rigid_pairs(p.rest, p.weights, 6);
  return {pairs.index, pairs.weight.to(torch::kFloat64)};
}

TEST(FitRestShape, RecoversAShapeOfTheBasisFromPartsTurnedApart) {
  const TwoParts p;
  const auto basis = stretch_basis(p);
  const auto beta = torch::tensor({0.4, -0.3, 0.5}, torch::kFloat64);
  const auto shape = p.rest + torch::matmul(basis, beta).reshape({120, 3});
  std::vector<torch::Tensor> frames{posed(shape, turn(0.3, 0.2, 0.9), turn(-1.1, 0.4, 0.2)),
                                    posed(shape, turn(2.0, 0.0, 0.1), turn(0.1, 0.1, 0.1))};
  const RigidPairs pairs64 = pairs_in_double(p);
  const auto fitted = fit_rest_shape(torch::stack(frames), p.rest, basis, pairs64, 6);
  for (int m = 0; m < 2; ++m) EXPECT_LT((fitted[m] - shape).abs().max().item<double>(), 1e-6) << "frame " << m;
  // The template's own rest, posed rigidly, fits to the template.
  const auto still = fit_rest_shape(p.rest.unsqueeze(0), p.rest, basis, pairs64, 6);
  EXPECT_LT((still[0] - p.rest).abs().max().item<double>(), 1e-9);
  // Fewer rounds are further off: the fit is Gauss-Newton, not one linear solve.
  const auto one = fit_rest_shape(torch::stack(frames), p.rest, basis, pairs64, 1);
  EXPECT_GT((one - shape).abs().max().item<double>(), 1e-6);
  EXPECT_THROW(fit_rest_shape(torch::stack(frames), p.rest, basis.narrow(0, 0, 300), pairs64), InvalidInput);
  // A direction that moves one part against the other, changing neither, is one that no rigid pair
  // sees: the fit leaves it at zero rather than guessing (shape_basis.h's directions all change parts).
  auto apart = torch::zeros({120, 3}, torch::kFloat64);
  apart.narrow(0, 60, 60).select(1, 0).fill_(1.0);
  apart -= apart.mean(0, true);
  const auto hidden = (apart / apart.norm()).reshape({360, 1});
  const auto moved = fit_rest_shape((p.rest + 0.3 * hidden.reshape({120, 3})).unsqueeze(0), p.rest, hidden, pairs64, 6);
  EXPECT_LT((moved[0] - p.rest).abs().max().item<double>(), 1e-9);
}

TEST(FitSharedRestShape, RecoversOneShapeFromFramesAcrossChunks) {
  const TwoParts p;
  const auto basis = stretch_basis(p);
  const auto shape = p.rest + torch::matmul(basis, torch::tensor({-0.2, 0.6, 0.3}, torch::kFloat64)).reshape({120, 3});
  // More frames than one chunk holds, so that the sum runs over two.
  const int64_t M = kSharedFitChunk + 5;
  std::vector<torch::Tensor> frames;
  for (int64_t m = 0; m < M; ++m) {
    const double t = 0.15 * static_cast<double>(m);
    frames.push_back(posed(shape, turn(0.3 + t, 0.2, 0.9 - t), turn(-1.1, 0.4 + t, 0.2)));
  }
  const RigidPairs pairs64 = pairs_in_double(p);
  const auto fitted = fit_shared_rest_shape(torch::stack(frames), p.rest, basis, pairs64, 6);
  ASSERT_EQ(fitted.sizes(), (std::vector<int64_t>{120, 3}));
  EXPECT_LT((fitted - shape).abs().max().item<double>(), 1e-6);
}

TEST(FitSharedRestShape, EqualsTheOneFrameFitForOneFrameAndForItsCopies) {
  const TwoParts p;
  const auto basis = stretch_basis(p);
  // A frame that no shape of the basis explains exactly (its parts also scaled), so that the fit
  // is a least-squares compromise and the rounds matter.
  auto frame = posed(p.rest + torch::matmul(basis, torch::tensor({0.5, 0.1, -0.4}, torch::kFloat64)).reshape({120, 3}),
                     turn(0.2, 1.0, 0.0), turn(0.0, -0.5, 0.7));
  frame.narrow(0, 0, 60).mul_(1.05);
  const RigidPairs pairs64 = pairs_in_double(p);
  const auto alone = fit_rest_shape(frame.unsqueeze(0), p.rest, basis, pairs64, 3)[0];
  EXPECT_GT((alone - p.rest).abs().max().item<double>(), 1e-2);  // the fit did move
  const auto one = fit_shared_rest_shape(frame.unsqueeze(0), p.rest, basis, pairs64, 3);
  EXPECT_LT((one - alone).abs().max().item<double>(), 1e-12);
  // Copies of the frame scale every normal equation alike (the ridge too), across both chunks.
  const auto copies = fit_shared_rest_shape(frame.unsqueeze(0).expand({2 * kSharedFitChunk + 3, 120, 3}), p.rest,
                                            basis, pairs64, 3);
  EXPECT_LT((copies - alone).abs().max().item<double>(), 1e-9);
  // Two different frames give neither one's fit.
  const auto other = posed(p.rest, turn(0.4, 0.0, 0.1), turn(0.3, 0.3, 0.3));
  const auto both = fit_shared_rest_shape(torch::stack({frame, other}), p.rest, basis, pairs64, 3);
  EXPECT_GT((both - alone).abs().max().item<double>(), 1e-3);
  EXPECT_GT((both - p.rest).abs().max().item<double>(), 1e-3);
  // Every chunk counts once, wherever a frame falls: one other frame after a chunk of copies, or
  // before them, gives the same fit, and not the copies' alone.
  std::vector<torch::Tensor> after(static_cast<std::size_t>(kSharedFitChunk), frame), before{other};
  after.push_back(other);
  before.insert(before.end(), static_cast<std::size_t>(kSharedFitChunk), frame);
  const auto last = fit_shared_rest_shape(torch::stack(after), p.rest, basis, pairs64, 3);
  const auto first = fit_shared_rest_shape(torch::stack(before), p.rest, basis, pairs64, 3);
  EXPECT_LT((last - first).abs().max().item<double>(), 1e-9);
  EXPECT_GT((last - alone).abs().max().item<double>(), 1e-5);
  EXPECT_THROW(fit_shared_rest_shape(frame.unsqueeze(0).narrow(0, 0, 0), p.rest, basis, pairs64), InvalidInput);
  EXPECT_THROW(fit_shared_rest_shape(frame, p.rest, basis, pairs64), InvalidInput);
}

}  // namespace
}  // namespace tstn::network
