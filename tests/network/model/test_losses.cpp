#include <gtest/gtest.h>

#include <torch/torch.h>

#include "tstn/geometry/core/error.h"
#include "tstn/network/model/losses.h"
#include "tstn/network/model/modules.h"

namespace tstn::network {
namespace {

torch::Tensor t(std::vector<double> v, std::vector<int64_t> shape) {
  return torch::tensor(v, torch::kFloat64).reshape(shape);
}

// A triangle (0,0,0), (1,0,0), (0,2,0) as identity; one frame, batch 1.
const std::vector<double> kTriangle = {0, 0, 0, 1, 0, 0, 0, 2, 0};

TEST(Losses, ReconstructionIsTheSummedSquaredError) {
  const auto g = t(kTriangle, {1, 1, 3, 3});
  auto p = g.clone();
  p.index_put_({0, 0, 1, 0}, 1.5);  // one vertex off by 0.5 in x
  p.index_put_({0, 0, 2, 1}, 1.0);  // another off by 1.0 in y
  EXPECT_DOUBLE_EQ(reconstruction_loss(p, g).item<double>(), 0.25 + 1.0);
  // The mean over a batch of two identical examples is the same.
  EXPECT_DOUBLE_EQ(reconstruction_loss(torch::cat({p, p}), torch::cat({g, g})).item<double>(), 1.25);
}

TEST(Losses, VelocityIgnoresAConstantOffsetAndCountsJitter) {
  const auto g = t(kTriangle, {1, 1, 3, 3}).repeat({1, 3, 1, 1});  // three frames, standing still
  // An error that is the same in every frame moves nothing: no velocity error.
  EXPECT_DOUBLE_EQ(velocity_loss(g + 0.5, g).item<double>(), 0.0);
  // One vertex 0.5 off in x in the middle frame only: two velocity errors of 0.5 each.
  auto p = g.clone();
  p.index_put_({0, 1, 2, 0}, 0.5);
  EXPECT_DOUBLE_EQ(velocity_loss(p, g).item<double>(), 0.25 + 0.25);
  EXPECT_DOUBLE_EQ(velocity_loss(p.slice(1, 0, 1), g.slice(1, 0, 1)).item<double>(), 0.0);  // one frame
}

TEST(Losses, IntrinsicByHand) {
  const auto identity = t(kTriangle, {1, 3, 3});
  const auto edges = torch::tensor({0, 1, 0, 2, 1, 2}, torch::kLong).reshape({3, 2});
  // Scale x by 2: edge 0-1 doubles (ratio 2), edge 0-2 keeps its length, edge 1-2 goes from
  // sqrt(5) to sqrt(8).
  const auto p = t({0, 0, 0, 2, 0, 0, 0, 2, 0}, {1, 1, 3, 3});
  const double expected = (1.0 + 0.0 + (std::sqrt(8.0) / std::sqrt(5.0) - 1.0)) / 3.0;
  EXPECT_NEAR(intrinsic_loss(p, identity, edges).item<double>(), expected, 1e-12);
  // A rigid motion leaves it at zero.
  const auto rotated = t({1, 1, 1, 1, 2, 1, -1, 1, 1}, {1, 1, 3, 3});
  EXPECT_NEAR(intrinsic_loss(rotated, identity, edges).item<double>(), 0.0, 1e-12);
}

TEST(Losses, IntrinsicGuardsZeroLengthEdges) {
  // Vertices 1 and 3 coincide in the identity: that edge is left out, not divided by zero.
  const auto identity = t({0, 0, 0, 1, 0, 0, 0, 2, 0, 1, 0, 0}, {1, 4, 3});
  const auto edges = torch::tensor({0, 1, 1, 3}, torch::kLong).reshape({2, 2});
  const auto p = t({0, 0, 0, 3, 0, 0, 0, 2, 0, 1, 5, 0}, {1, 1, 4, 3});
  const auto loss = intrinsic_loss(p, identity, edges);
  EXPECT_TRUE(std::isfinite(loss.item<double>()));
  EXPECT_NEAR(loss.item<double>(), 2.0, 1e-12);  // only edge 0-1: ratio 3
}

TEST(Losses, ExtrinsicEqualsItsDefinitionBelowTheBudget) {
  torch::manual_seed(2);
  const auto p = torch::randn({2, 3, 7, 3}, torch::kFloat64);
  const auto g = torch::randn({2, 3, 7, 3}, torch::kFloat64);
  double expected = 0;
  for (int b = 0; b < 2; ++b) {
    for (int f = 0; f < 3; ++f) {
      double frame = 0;
      for (int i = 0; i < 7; ++i) {
        for (int j = i + 1; j < 7; ++j) {
          const double dp = (p[b][f][i] - p[b][f][j]).norm().item<double>();
          const double dg = (g[b][f][i] - g[b][f][j]).norm().item<double>();
          frame += (dp - dg) * (dp - dg);
        }
      }
      expected += frame / 7.0;
    }
  }
  expected /= 6.0;  // mean over the batch's frames
  EXPECT_NEAR(extrinsic_loss(p, g, 2048).item<double>(), expected, 1e-12);
  EXPECT_NEAR(extrinsic_loss(g, g, 2048).item<double>(), 0.0, 1e-15);
}

TEST(Losses, ExtrinsicAboveTheBudgetUsesAFreshSubset) {
  const auto p = torch::randn({1, 1, 50, 3}, torch::kFloat64);
  const auto g = torch::randn({1, 1, 50, 3}, torch::kFloat64);
  torch::Generator gen = at::detail::createCPUGenerator(5);
  const double a = extrinsic_loss(p, g, 10, &gen).item<double>();
  const double b = extrinsic_loss(p, g, 10, &gen).item<double>();
  EXPECT_NE(a, b);  // a new subset each call
  torch::Generator again = at::detail::createCPUGenerator(5);
  EXPECT_EQ(extrinsic_loss(p, g, 10, &again).item<double>(), a);  // seeded
  EXPECT_NEAR(extrinsic_loss(g, g, 10, &gen).item<double>(), 0.0, 1e-15);
}

TEST(Losses, ExtrinsicHasAGradientAtCoincidentPoints) {
  auto p = torch::zeros({1, 1, 3, 3}, torch::kFloat64).requires_grad_(true);
  const auto g = t(kTriangle, {1, 1, 3, 3});
  extrinsic_loss(p, g, 2048).backward();
  EXPECT_TRUE(torch::isfinite(p.grad()).all().item<bool>());
}

TEST(Losses, DiscriminatorLearnsToTellRealFromFake) {
  torch::manual_seed(3);
  NetworkOptions o;
  o.num_vertices = 30;
  o.width = 16;
  Discriminator d(o);
  torch::optim::Adam adam(d->parameters(), torch::optim::AdamOptions(1e-3).betas({0.9, 0.999}));
  const auto real = torch::randn({8, 30, 3}) * 0.3;
  const auto fake = torch::randn({8, 30, 3}) * 0.3 + 0.5;
  const auto before = d->parameters()[0].clone();
  const double first = discriminator_loss(d->forward(real), d->forward(fake)).item<double>();
  for (int step = 0; step < 50; ++step) {
    adam.zero_grad();
    const auto loss = discriminator_loss(d->forward(real), d->forward(fake));
    loss.backward();
    adam.step();
  }
  const double last = discriminator_loss(d->forward(real), d->forward(fake)).item<double>();
  EXPECT_GT((d->parameters()[0] - before).abs().max().item<double>(), 0.0);  // D's own parameters move
  EXPECT_LT(last, 0.5 * first);                                              // and its loss responds
  EXPECT_GT(generator_adversarial_loss(d->forward(fake)).item<double>(), 1.0);  // fakes are now caught
}

}  // namespace
}  // namespace tstn::network
