#include <gtest/gtest.h>

#include <torch/torch.h>

#include "test_support.h"
#include "tstn/error.h"
#include "tstn/geometry/primitives.h"
#include "tstn/network/inference.h"
#include "tstn/network/tensor_convert.h"
#include "tstn/network/trainer.h"

namespace tstn::network {
namespace {

using test::expect_error;
using test::TempDir;

// Ellipsoid identities under one shared twisting, bending motion, in memory.
std::shared_ptr<MemoryExamples> synthetic(int T = 4, int frames = 12) {
  const geometry::Mesh base = geometry::make_icosphere(1, 0.5);  // 42 vertices
  const double radii[4][3] = {{1.0, 1.6, 0.8}, {1.4, 1.2, 1.0}, {0.8, 1.9, 0.7}, {1.2, 1.4, 0.9}};
  std::vector<torch::Tensor> seqs;
  for (const auto& r : radii) {
    std::vector<torch::Tensor> f;
    for (int t = 0; t < frames; ++t) {
      geometry::Vertices V = base.V;
      for (Eigen::Index v = 0; v < V.rows(); ++v) {
        const double y = V(v, 1);
        const double a = 0.6 * std::sin(0.5 * t) * y;  // twist grows with height
        const double x = V(v, 0), z = V(v, 2);
        V(v, 0) = r[0] * (std::cos(a) * x - std::sin(a) * z) + 0.3 * std::sin(0.4 * t) * y * y;
        V(v, 2) = r[2] * (std::sin(a) * x + std::cos(a) * z);
        V(v, 1) = r[1] * y;
      }
      f.push_back(to_tensor(V));
    }
    seqs.push_back(torch::stack(f));
  }
  std::vector<MemoryExamples::Item> train, val;
  for (std::size_t s = 0; s < 3; ++s) {
    for (std::size_t g = 0; g < 3; ++g) {
      for (std::size_t f = 0; f + static_cast<std::size_t>(T) <= static_cast<std::size_t>(frames); ++f) {
        if (s != g) train.push_back({s, g, f});
      }
    }
  }
  for (std::size_t f = 0; f + static_cast<std::size_t>(T) <= static_cast<std::size_t>(frames); ++f) val.push_back({0, 3, f});
  return std::make_shared<MemoryExamples>(base.F, seqs, T, train, val);
}

NetworkOptions tiny(int T = 4) {
  NetworkOptions o;
  o.window = T;
  o.width = 16;
  o.global_hidden = 16;
  o.lstm_hidden = 8;
  o.lstm_layers = 1;
  return o;
}

TrainOptions quick(int epochs, int steps) {
  TrainOptions t;
  t.epochs = epochs;
  t.steps_per_epoch = steps;
  t.validation_examples = 4;
  return t;
}

TEST(Trainer, ResumeContinuesExactly) {
  TempDir dir;
  const auto data = synthetic();
  std::vector<double> uninterrupted, resumed;
  {
    Trainer a(tiny(), quick(2, 5), data);
    a.run([&](int, const StepLosses& l) { uninterrupted.push_back(l.generator_total); },
          [&](const EpochReport& r) {
            if (r.epoch == 1) a.save(dir / "epoch1.pt");
          });
  }
  {
    Trainer b(tiny(), quick(2, 5), data);
    b.resume(dir / "epoch1.pt");
    EXPECT_EQ(b.steps_taken(), 5);
    EXPECT_EQ(b.epochs_done(), 1);
    b.run([&](int, const StepLosses& l) { resumed.push_back(l.generator_total); }, {});
  }
  ASSERT_EQ(uninterrupted.size(), 10u);
  ASSERT_EQ(resumed.size(), 5u);
  for (std::size_t k = 0; k < 5; ++k) EXPECT_DOUBLE_EQ(resumed[k], uninterrupted[5 + k]) << k;
}

TEST(Trainer, TheDiscriminatorTrains) {
  const auto data = synthetic();
  Trainer t(tiny(), quick(1, 8), data);
  std::vector<torch::Tensor> before;
  for (const auto& p : t.discriminator()->parameters()) before.push_back(p.detach().clone());
  double d_loss = 0;
  t.run([&](int, const StepLosses& l) { d_loss = l.discriminator; }, {});
  double moved = 0;
  for (std::size_t k = 0; k < before.size(); ++k) {
    moved += (t.discriminator()->parameters()[k] - before[k]).abs().sum().item<double>();
  }
  EXPECT_GT(moved, 0.0);
  EXPECT_GT(d_loss, 0.0);
  // Switching L_adv off leaves D untouched.
  TrainOptions off = quick(1, 3);
  off.weights.adversarial = 0;
  Trainer u(tiny(), off, data);
  const auto d0 = u.discriminator()->parameters()[0].detach().clone();
  u.run({}, {});
  EXPECT_TRUE(torch::equal(u.discriminator()->parameters()[0], d0));
}

TEST(Trainer, TrainingLowersTheValidationError) {
  const auto data = synthetic();
  Trainer t(tiny(), quick(1, 1), data);
  const double before = t.validate(8).first;
  TrainOptions longer = quick(1, 300);
  Trainer u(tiny(), longer, data);
  u.run({}, {});
  const double after = u.validate(8).first;
  EXPECT_LT(after, 0.7 * before) << before << " -> " << after;
}

TEST(Checkpoints, MismatchesAndDamageAreRefused) {
  TempDir dir;
  const auto data = synthetic();
  Trainer t(tiny(), quick(1, 2), data);
  t.run({}, {});
  t.save(dir / "m.pt");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"m.pt"});  // atomic: nothing else left
  NetworkOptions wider = tiny();
  wider.width = 24;
  Trainer w(wider, quick(1, 1), data);
  expect_error<ModelError>([&] { w.resume(dir / "m.pt"); }, {"m.pt", "width 16", "asks for 24"});
  NetworkOptions other = tiny();
  other.temporal = Temporal::kPointwise;
  Trainer p(other, quick(1, 1), data);
  expect_error<ModelError>([&] { p.resume(dir / "m.pt"); }, {"temporal global", "pointwise"});
  const auto data3 = synthetic(3);
  Trainer s(tiny(3), quick(1, 1), data3);
  expect_error<ModelError>([&] { s.resume(dir / "m.pt"); }, {"window 4", "asks for 3"});
  // The loaded model carries its template and options.
  const LoadedModel m = load_model(dir / "m.pt");
  EXPECT_EQ(m.info.network.num_vertices, 42);
  EXPECT_EQ(m.info.step, 2);
  EXPECT_EQ(m.faces, data->faces());
  // Damage and absence.
  std::string bytes = test::read_text(dir / "m.pt");
  test::write_text(dir / "cut.pt", bytes.substr(0, bytes.size() / 2));
  expect_error<ModelError>([&] { load_model(dir / "cut.pt"); }, {"cut.pt", "corrupt"});
  test::write_text(dir / "text.pt", "hello");
  expect_error<ModelError>([&] { load_model(dir / "text.pt"); }, {"text.pt"});
  expect_error<IoError>([&] { load_model(dir / "none.pt"); }, {"none.pt"});
  // Another schema.
  torch::serialize::OutputArchive a;
  a.write("meta", c10::IValue(std::string("format=tstn-checkpoint\nschema=99\n")));
  a.save_to((dir / "future.pt").string());
  expect_error<ModelError>([&] { load_model(dir / "future.pt"); }, {"schema 99"});
  EXPECT_THROW(t.save(dir / "no" / "x.pt"), IoError);
}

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
