#include <gtest/gtest.h>

#include <torch/torch.h>

#include "tstn/geometry/core/error.h"
#include "tstn/network/model/flops.h"
#include "tstn/network/model/losses.h"
#include "tstn/network/model/modules.h"

namespace tstn::network {
namespace {

NetworkOptions small(Temporal temporal, int T, int N = 40) {
  NetworkOptions o;
  o.num_vertices = N;
  o.window = T;
  o.width = 32;
  o.temporal = temporal;
  o.global_hidden = 24;
  o.lstm_hidden = 16;
  o.lstm_layers = 2;
  o.pointwise_hidden = 8;
  return o;
}

TEST(Modules, OutputShapesForEveryVariantAndWindow) {
  torch::manual_seed(0);
  for (Temporal temporal : {Temporal::kGlobal, Temporal::kPointwise, Temporal::kNone}) {
    for (int T : {1, 4}) {
      SCOPED_TRACE(to_string(temporal) + " T=" + std::to_string(T));
      const NetworkOptions o = small(temporal, T);
      Generator g(o);
      const auto pose = torch::randn({2, T, 40, 3});
      const auto identity = torch::randn({2, 40, 3});
      const auto out = g->forward(pose, identity);
      EXPECT_EQ(out.sizes(), (std::vector<int64_t>{2, T, 40, 3}));
      EXPECT_LE(out.abs().max().item<double>(), 2.0);  // 2 tanh
      // Inside, per-vertex features are channels-first [B T, C, N].
      const auto frames = pose.reshape({2 * T, 40, 3}).transpose(1, 2);
      EXPECT_EQ(SpatialEncoder(32)->forward(frames).sizes(), (std::vector<int64_t>{2 * T, 32, 40}));
      if (temporal != Temporal::kNone) {
        TemporalEncoder e(o);
        EXPECT_EQ(e->forward(pose, torch::randn({2 * T, 32, 40})).sizes(), (std::vector<int64_t>{2 * T, 3, 40}));
      }
      Discriminator d(o);
      const auto p = d->forward(out.reshape({2 * T, 40, 3}));
      EXPECT_EQ(p.sizes(), (std::vector<int64_t>{2 * T, 1}));
      EXPECT_TRUE((p > 0).all().item<bool>() && (p < 1).all().item<bool>());
    }
  }
}

TEST(Modules, MaxPoolingAcceptsAnIdentityOfAnotherTopology) {
  NetworkOptions o = small(Temporal::kPointwise, 4);
  o.pose_pool = PosePool::kMax;
  o.pooled_discriminator = true;
  Generator g(o);
  const auto out = g->forward(torch::randn({1, 4, 40, 3}), torch::randn({1, 77, 3}));
  EXPECT_EQ(out.sizes(), (std::vector<int64_t>{1, 4, 77, 3}));
  Discriminator d(o);
  EXPECT_EQ(d->forward(torch::randn({3, 55, 3})).sizes(), (std::vector<int64_t>{3, 1}));
}

TEST(Modules, BadShapesAndOptionsAreRefused) {
  Generator g(small(Temporal::kGlobal, 4));
  EXPECT_THROW(g->forward(torch::randn({1, 3, 40, 3}), torch::randn({1, 40, 3})), InvalidInput);  // T
  EXPECT_THROW(g->forward(torch::randn({1, 4, 40, 3}), torch::randn({1, 41, 3})), InvalidInput);  // N
  EXPECT_THROW(g->forward(torch::randn({1, 4, 40}), torch::randn({1, 40, 3})), InvalidInput);
  NetworkOptions bad = small(Temporal::kGlobal, 4);
  bad.pose_pool = PosePool::kMax;
  EXPECT_THROW(bad.validate(), InvalidInput);
  bad = small(Temporal::kGlobal, 9);
  EXPECT_THROW(bad.validate(), InvalidInput);
  EXPECT_THROW(parse_temporal("lstm"), InvalidInput);
  const NetworkOptions npt = single_frame_options(40, 32);
  EXPECT_EQ(npt.window, 1);
  EXPECT_EQ(npt.temporal, Temporal::kNone);
  EXPECT_EQ(npt.decoder_channels(), 35);
}

TEST(Modules, GradientReachesEveryParameter) {
  torch::manual_seed(1);
  for (Temporal temporal : {Temporal::kGlobal, Temporal::kPointwise, Temporal::kNone}) {
    SCOPED_TRACE(to_string(temporal));
    Generator g(small(temporal, 4));
    const auto out = g->forward(torch::randn({2, 4, 40, 3}), torch::randn({2, 40, 3}));
    out.pow(2).sum().backward();
    for (const auto& p : g->named_parameters()) {
      ASSERT_TRUE(p.value().grad().defined()) << p.key();
      EXPECT_GT(p.value().grad().abs().sum().item<double>(), 0.0) << p.key();
    }
  }
}

// The options beyond the paper: every combination runs, learns through every parameter, and adds
// exactly the parameters it says.
TEST(Modules, GlobalCodesMlpDecoderAndDisplacementOutput) {
  torch::manual_seed(2);
  const NetworkOptions paper = small(Temporal::kGlobal, 4);
  EXPECT_TRUE(paper.paper_decoder());
  for (bool codes : {false, true}) {
    for (DecoderKind decoder : {DecoderKind::kSpadain, DecoderKind::kMlp}) {
      for (OutputKind output : {OutputKind::kAbsolute, OutputKind::kDisplacement}) {
        SCOPED_TRACE(std::to_string(codes) + " " + to_string(decoder) + " " + to_string(output));
        NetworkOptions o = paper;
        o.global_codes = codes;
        o.decoder = decoder;
        o.output = output;
        EXPECT_EQ(o.decoder_channels(), 32 + 3 + 3 + (codes ? 3 * 32 + 3 : 0));
        Generator g(o);
        const auto pose = torch::randn({2, 4, 40, 3});
        const auto out = g->forward(pose, torch::randn({2, 40, 3}));
        ASSERT_EQ(out.sizes(), (std::vector<int64_t>{2, 4, 40, 3}));
        out.pow(2).sum().backward();
        for (const auto& p : g->named_parameters()) {
          ASSERT_TRUE(p.value().grad().defined()) << p.key();
          EXPECT_GT(p.value().grad().abs().sum().item<double>(), 0.0) << p.key();
        }
        if (codes) {
          Generator without([&] { NetworkOptions x = o; x.global_codes = false; return x; }());
          if (decoder == DecoderKind::kMlp) {
            // E_s on the identity, and the MLP's first layer's wider input (3 W + 3 more, to W).
            EXPECT_EQ(count_parameters(*g) - count_parameters(*without),
                      count_parameters(*SpatialEncoder(32)) + (3 * 32 + 3) * 32);
          } else {
            // The SPAdaIN decoder is as wide as its input, so it grows with it.
            EXPECT_GT(count_parameters(*g) - count_parameters(*without), count_parameters(*SpatialEncoder(32)));
          }
        }
        if (output == OutputKind::kDisplacement) {
          // A zero last layer predicts no displacement: the pose frame itself.
          torch::NoGradGuard no_grad;
          for (auto& p : g->named_parameters()) {
            if (p.key().rfind("decoder.fc4.", 0) == 0) p.value().zero_();
          }
          EXPECT_TRUE(torch::allclose(g->forward(pose, torch::randn({2, 40, 3})), pose));
        }
      }
    }
  }
  NetworkOptions pooled = small(Temporal::kPointwise, 4);
  pooled.pose_pool = PosePool::kMax;
  pooled.global_codes = true;
  EXPECT_THROW(pooled.validate(), InvalidInput);  // the pose's vertices are not the identity's
  EXPECT_THROW(parse_decoder("transformer"), InvalidInput);
  EXPECT_THROW(parse_output("relative"), InvalidInput);
}

TEST(Modules, ThePaperSizedModelHasThePapersParameterCount) {
  NetworkOptions o;
  o.num_vertices = 6890;
  o.window = 4;
  o.width = 1024;
  Generator g(o);
  Discriminator d(o);
  // docs/design.md: G (with E_s and E_t) 34.9 M parameters, D 10.7 M. D's MLP 3N -> 512 -> 128 -> 1
  // has exactly 10.65 M, which the design rounds up.
  EXPECT_NEAR(static_cast<double>(count_parameters(*g)), 34.9e6, 0.05e6);
  EXPECT_EQ(count_parameters(*d), 3 * 6890 * 512 + 512 + 512 * 128 + 128 + 128 + 1);
  EXPECT_NEAR(static_cast<double>(count_parameters(*d)), 10.7e6, 0.06e6);
  // docs/design.md: a forward pass costs about 330 GFLOP.
  EXPECT_NEAR(generator_forward_flops(o) / 1e9, 330.0, 15.0);
}

TEST(Modules, InstanceNormNormalisesEachChannelOverVertices) {
  const auto x = torch::randn({2, 4, 50}, torch::kFloat64) * 3.0 + 1.0;  // [B, C, N]
  const auto y = instance_norm(x);
  EXPECT_LT(y.mean(2).abs().max().item<double>(), 1e-12);
  EXPECT_NEAR(y.pow(2).mean(2).mean().item<double>(), 1.0, 1e-4);
  // The textbook definition, channel by channel.
  const auto mean = x.mean(2, true);
  const auto var = (x - mean).pow(2).mean(2, true);
  EXPECT_TRUE(torch::allclose(y, (x - mean) / torch::sqrt(var + 1e-5), 1e-9, 1e-9));
}

TEST(Modules, PointwiseEqualsALinearLayerOnChannelsLast) {
  torch::manual_seed(3);
  Pointwise pointwise(5, 7);
  torch::manual_seed(3);
  torch::nn::Linear linear(5, 7);
  // Same initialisation, same parameter names and shapes (the checkpoint format).
  EXPECT_TRUE(torch::equal(pointwise->named_parameters()["weight"], linear->weight));
  EXPECT_TRUE(torch::equal(pointwise->named_parameters()["bias"], linear->bias));
  const auto x = torch::randn({2, 5, 11});  // [B, C, N]
  const auto y = pointwise->forward(x);
  const auto expected = linear->forward(x.transpose(1, 2)).transpose(1, 2);
  EXPECT_TRUE(torch::allclose(y, expected, 1e-5, 1e-6));
}

}  // namespace
}  // namespace tstn::network
