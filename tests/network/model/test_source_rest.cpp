// The carry_source generator's estimate of a posed frame's own rest: rigid pairs keep only pairs that
// no pose changes, and the Gauss-Newton fit recovers a shape of the basis from a frame whose parts
// were turned apart.
#include <gtest/gtest.h>

#include <cmath>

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

TEST(FitRestShape, RecoversAShapeOfTheBasisFromPartsTurnedApart) {
  const TwoParts p;
  // A basis of three directions, orthonormal and free of translation: the parts stretched along
  // an axis each, about their own centres.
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
  const auto basis = std::get<0>(torch::linalg_qr(flat));  // [360, 3]
  const auto beta = torch::tensor({0.4, -0.3, 0.5}, torch::kFloat64);
  const auto shape = p.rest + torch::matmul(basis, beta).reshape({120, 3});
  // Two frames: each part of the shape turned and moved on its own; the blended points between
  // them belong to no rigid pair, so where they go does not matter.
  std::vector<torch::Tensor> frames;
  for (const auto& turns : {std::pair{turn(0.3, 0.2, 0.9), turn(-1.1, 0.4, 0.2)}, std::pair{turn(2.0, 0.0, 0.1), turn(0.1, 0.1, 0.1)}}) {
    auto f = shape.clone();
    f.narrow(0, 0, 60).copy_(torch::matmul(shape.narrow(0, 0, 60), turns.first.t()) + 0.7);
    f.narrow(0, 60, 60).copy_(torch::matmul(shape.narrow(0, 60, 60), turns.second.t()) - 0.2);
    frames.push_back(f);
  }
  const RigidPairs pairs = rigid_pairs(p.rest, p.weights, 6);
  const RigidPairs pairs64{pairs.index, pairs.weight.to(torch::kFloat64)};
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

}  // namespace
}  // namespace tstn::network
