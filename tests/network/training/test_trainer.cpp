#include <gtest/gtest.h>

#include <torch/torch.h>

#include <Eigen/Geometry>
#include <cmath>

#include "network_fixtures.h"
#include "test_support.h"
#include "tstn/geometry/core/error.h"
#include "tstn/geometry/mesh/edges.h"
#include "tstn/geometry/mesh/primitives.h"
#include "tstn/network/model/checkpoint.h"
#include "tstn/network/model/skinning_rig.h"
#include "tstn/network/model/tensor_convert.h"
#include "tstn/network/training/trainer.h"

namespace tstn::network {
namespace {

using test::expect_error;
using test::quick;
using test::synthetic;
using test::TempDir;
using test::tiny;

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
  std::vector<double> d_losses;
  t.run([&](int, const StepLosses& l) { d_losses.push_back(l.discriminator); }, {});
  double moved = 0;
  for (std::size_t k = 0; k < before.size(); ++k) {
    moved += (t.discriminator()->parameters()[k] - before[k]).abs().sum().item<double>();
  }
  EXPECT_GT(moved, 0.0);
  // An untrained D is near chance on real and fake alike, so its first loss is the loss of a D that
  // says 0.5 to everything (issue 30: `d_loss > 0` could not fail).
  const double chance = discriminator_loss(torch::full({4, 1}, 0.5), torch::full({4, 1}, 0.5)).item<double>();
  ASSERT_EQ(d_losses.size(), 8u);
  EXPECT_NEAR(d_losses.front(), chance, 0.1 * chance);
  // Switching L_adv off leaves D untouched.
  TrainOptions off = quick(1, 3);
  off.weights.adversarial = 0;
  Trainer u(tiny(), off, data);
  const auto d0 = u.discriminator()->parameters()[0].detach().clone();
  u.run({}, {});
  EXPECT_TRUE(torch::equal(u.discriminator()->parameters()[0], d0));
}

// The trainer runs G forward once a step and lets D's update reuse the result detached. The paper's
// step runs G a second time without gradients for D. Both must move G and D the same way: this
// takes the paper's step by hand on twins of the trainer's modules and compares.
TEST(Trainer, OneForwardServesBothUpdatesAsThePapersTwoForwardsDo) {
  const geometry::Mesh base = geometry::make_icosphere(1, 0.5);
  std::vector<torch::Tensor> sequences;
  for (int i = 0; i < 2; ++i) {
    const auto t = torch::arange(12, torch::kFloat32).reshape({12, 1, 1});
    sequences.push_back(to_tensor(base.V).unsqueeze(0) * (1.0 + 0.2 * i) + 0.05 * torch::sin(0.7 * t + i));
  }
  const std::vector<MemoryExamples::Item> items = {{0, 1, 0}};
  const auto data = std::make_shared<MemoryExamples>(base.F, sequences, 4, items, items);
  NetworkOptions o = tiny();
  o.num_vertices = 42;
  // Weights other than 1, and L_vel on, so that a weight the step ignored would show (issue 30).
  TrainOptions options = quick(1, 1);
  options.weights = {1.3, 0.7, 0.4, 0.2, 5.0};
  Trainer trainer(o, options, data);
  torch::manual_seed(options.seed);  // the trainer's initialisation, in its order
  Generator g(o);
  Discriminator d(o);
  for (std::size_t k = 0; k < g->parameters().size(); ++k) {
    ASSERT_TRUE(torch::equal(g->parameters()[k], trainer.generator()->parameters()[k])) << k;
  }
  const auto adam = torch::optim::AdamOptions(1e-3).betas({0.9, 0.999});
  torch::optim::Adam g_opt(g->parameters(), adam), d_opt(d->parameters(), adam);
  const Example e = data->get(geometry::Split::kTrain, 0);
  const auto pose = e.pose.unsqueeze(0), identity = e.identity.unsqueeze(0), target = e.target.unsqueeze(0);
  const auto edges = to_tensor(geometry::edges(base.F));
  torch::Tensor fake;
  {
    torch::NoGradGuard no_grad;
    fake = g->forward(pose, identity).reshape({4, 42, 3});
  }
  d_opt.zero_grad();
  discriminator_loss(d->forward(target.reshape({4, 42, 3})), d->forward(fake)).backward();
  d_opt.step();
  g_opt.zero_grad();
  const auto pred = g->forward(pose, identity);
  (1.3 * reconstruction_loss(pred, target) + 0.7 * intrinsic_loss(pred, identity, edges) +
   0.4 * extrinsic_loss(pred, target, 2048, nullptr) + 0.2 * generator_adversarial_loss(d->forward(pred.reshape({4, 42, 3}))) +
   5.0 * velocity_loss(pred, target))
      .backward();
  // Adam's first step moves every weight by about the rate, whatever the size of its gradient, so
  // weights whose gradient is rounding noise (the biases in front of an instance norm, zero in
  // exact arithmetic) land anywhere within the rate: they are left out of the comparison.
  std::vector<torch::Tensor> informative;
  for (const auto& p : g->parameters()) informative.push_back(p.grad().abs() > 1e-5);
  g_opt.step();

  trainer.step();
  int64_t compared = 0, total = 0;
  for (std::size_t k = 0; k < g->parameters().size(); ++k) {
    const auto& mask = informative[k];
    EXPECT_TRUE(torch::allclose(g->parameters()[k].masked_select(mask),
                                trainer.generator()->parameters()[k].masked_select(mask), 1e-5, 1e-7))
        << "G " << g->named_parameters().keys()[k];
    compared += mask.sum().item<int64_t>();
    total += mask.numel();
  }
  EXPECT_GT(compared, total * 9 / 10);
  for (std::size_t k = 0; k < d->parameters().size(); ++k) {
    EXPECT_TRUE(torch::allclose(d->parameters()[k], trainer.discriminator()->parameters()[k], 1e-5, 1e-7)) << "D " << k;
  }
  // And the step moved them: the comparison is not between two untouched models.
  EXPECT_FALSE(torch::equal(g->parameters()[0], Generator(o)->parameters()[0]));
}

// Against a yardstick, not only an untrained network (issue 30): 300 steps must beat copying the
// pose, on the examples validate() reads.
TEST(Trainer, TrainingBeatsCopyingThePose) {
  const auto data = synthetic();
  const std::size_t n = data->size(geometry::Split::kValidation), k = std::min<std::size_t>(8, n);
  double pose_copy = 0;
  for (std::size_t i = 0; i < k; ++i) {
    const Example e = data->get(geometry::Split::kValidation, i * n / k);
    pose_copy += (e.pose - e.target).pow(2).sum(-1).mean(-1).sqrt().mean().item<double>() / static_cast<double>(k);
  }
  Trainer t(tiny(), quick(1, 1), data);
  const double before = t.validate(8).first;
  Trainer u(tiny(), quick(1, 300), data);
  u.run({}, {});
  const double after = u.validate(8).first;
  EXPECT_LT(after, pose_copy) << "untrained " << before << ", trained " << after << ", pose-copy " << pose_copy;
  EXPECT_LT(after, 0.7 * before) << before << " -> " << after;
}

// The options beyond the paper travel in the checkpoint; a paper model's metadata names none.
TEST(Trainer, WarmUpThenCosineDecay) {
  TrainOptions o;
  o.epochs = 2;
  o.steps_per_epoch = 50;  // 100 steps
  o.learning_rate = 1e-3;
  EXPECT_DOUBLE_EQ(learning_rate_at(o, 0), 1e-3);  // the paper's: constant
  EXPECT_DOUBLE_EQ(learning_rate_at(o, 99), 1e-3);
  o.warmup_steps = 10;
  EXPECT_NEAR(learning_rate_at(o, 0), 1e-4, 1e-12);  // linear from 0: step k uses (k+1)/10
  EXPECT_NEAR(learning_rate_at(o, 4), 5e-4, 1e-12);
  EXPECT_DOUBLE_EQ(learning_rate_at(o, 10), 1e-3);
  o.schedule = LrSchedule::kCosine;
  o.final_lr_fraction = 0.1;
  EXPECT_DOUBLE_EQ(learning_rate_at(o, 10), 1e-3);    // the decay starts at the full rate
  EXPECT_NEAR(learning_rate_at(o, 99), 1e-4, 1e-12);  // and ends at the fraction
  for (std::int64_t k = 11; k < 100; ++k) EXPECT_LT(learning_rate_at(o, k), learning_rate_at(o, k - 1)) << k;
  EXPECT_NEAR(learning_rate_at(o, 54), 1e-4 + 0.5 * 9e-4 * (1 + std::cos(M_PI * 44.0 / 89.0)), 1e-12);
  EXPECT_EQ(parse_schedule(to_string(LrSchedule::kCosine)), LrSchedule::kCosine);
  expect_error<InvalidInput>([] { parse_schedule("linear"); }, {"linear", "constant or cosine"});
}

TEST(Trainer, TheStepUsesTheScheduleAndClipsTheGradient) {
  const auto data = synthetic();
  TrainOptions o = quick(1, 4);
  o.warmup_steps = 4;
  o.clip_norm = 1e-3;  // far below any gradient norm here
  Trainer t(tiny(), o, data);
  for (int k = 0; k < 3; ++k) {
    const StepLosses l = t.step();
    EXPECT_NEAR(l.learning_rate, o.learning_rate * (k + 1) / 4.0, 1e-15) << k;
    EXPECT_GT(l.gradient_norm, o.clip_norm) << "the reported norm is the one before clipping";
    double squared = 0;
    for (const auto& p : t.generator()->parameters()) {
      if (p.grad().defined()) squared += p.grad().pow(2).sum().item<double>();
    }
    EXPECT_LE(std::sqrt(squared), o.clip_norm * (1 + 1e-4)) << "G's gradient after clipping, step " << k;
  }
  TrainOptions bad = quick(1, 1);
  bad.final_lr_fraction = 2;
  expect_error<InvalidInput>([&] { Trainer u(tiny(), bad, data); }, {"final fraction"});
}

TEST(Checkpoints, TheOptionsBeyondThePaperRoundTrip) {
  TempDir dir;
  const auto data = synthetic();
  NetworkOptions o = tiny();
  o.global_codes = true;
  o.decoder = DecoderKind::kMlp;
  o.output = OutputKind::kDisplacement;
  Trainer t(o, quick(1, 2), data);
  t.run({}, {});
  t.save(dir / "m.pt");
  LoadedModel m = load_model(dir / "m.pt");
  EXPECT_TRUE(m.info.network.global_codes);
  EXPECT_EQ(m.info.network.decoder, DecoderKind::kMlp);
  EXPECT_EQ(m.info.network.output, OutputKind::kDisplacement);
  const Example e = data->get(geometry::Split::kValidation, 0);
  torch::NoGradGuard no_grad;
  EXPECT_TRUE(torch::equal(t.generator()->forward(e.pose.unsqueeze(0), e.identity.unsqueeze(0)),
                           m.generator->forward(e.pose.unsqueeze(0), e.identity.unsqueeze(0))));
  CheckpointInfo paper;
  paper.network = tiny();
  paper.network.num_vertices = 40;
  const std::string text = encode_checkpoint_info(paper);
  for (const char* key : {"global_codes", "decoder=", "output="}) EXPECT_EQ(text.find(key), std::string::npos) << key;
  EXPECT_TRUE(decode_checkpoint_info(text, "m.pt").network.paper_decoder());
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

// A checkpoint with the metadata and generator of `from` and the given faces tensor.
void write_with_faces(const std::filesystem::path& from, const torch::Tensor& faces, const std::filesystem::path& to) {
  torch::serialize::InputArchive in;
  in.load_from(from.string());
  c10::IValue meta;
  in.read("meta", meta);
  torch::serialize::OutputArchive out, g;
  load_model(from).generator->save(g);
  out.write("meta", meta);
  out.write("faces", faces);
  out.write("generator", g);
  out.save_to(to.string());
}

TEST(Checkpoints, AFlippedBitInAWeightIsCaughtByTheChecksum) {
  TempDir dir;
  Trainer t(tiny(), quick(1, 1), synthetic());
  t.save(dir / "m.pt");
  LoadedModel m = load_model(dir / "m.pt");
  EXPECT_FALSE(m.info.checksum.empty());
  {
    torch::NoGradGuard no_grad;
    auto p = m.generator->parameters().front();
    auto* bits = static_cast<std::uint32_t*>(p.data_ptr());
    bits[0] ^= 1u << 20;  // one bit of one float: it once loaded and ran, 7.6 cm off
  }
  torch::serialize::InputArchive in;
  in.load_from((dir / "m.pt").string());
  c10::IValue meta;
  in.read("meta", meta);
  torch::serialize::OutputArchive out, g;
  m.generator->save(g);
  out.write("meta", meta);
  out.write("faces", to_tensor(m.faces));
  out.write("generator", g);
  out.save_to((dir / "flipped.pt").string());
  expect_error<ModelError>([&] { load_model(dir / "flipped.pt"); }, {"flipped.pt", "checksum"});
  // An inference-only copy keeps a checksum of its own, and no training checksum.
  save_model(load_model(dir / "m.pt"), dir / "ship.pt");
  const LoadedModel ship = load_model(dir / "ship.pt");
  EXPECT_FALSE(ship.info.checksum.empty());
  EXPECT_NE(ship.info.checksum, m.info.checksum);  // its metadata differs: no training checksum
  EXPECT_TRUE(ship.info.training_checksum.empty());
  EXPECT_FALSE(m.info.training_checksum.empty());
  // A schema-1 checkpoint written before tstn kept a checksum (no such line in its metadata) still
  // loads; in schema 2 the same is damage.
  std::string text = meta.toStringRef();
  text.replace(text.find("schema=2\n"), 9, "schema=1\n");
  text.erase(text.find("training_checksum="), text.find('\n', text.find("training_checksum=")) + 1 - text.find("training_checksum="));
  const auto at = text.find("checksum=");
  ASSERT_NE(at, std::string::npos);
  text.erase(at, text.find('\n', at) - at + 1);
  torch::serialize::OutputArchive old, og;
  load_model(dir / "m.pt").generator->save(og);
  old.write("meta", c10::IValue(text));
  old.write("faces", to_tensor(m.faces));
  old.write("generator", og);
  old.save_to((dir / "old.pt").string());
  const LoadedModel legacy = load_model(dir / "old.pt");
  EXPECT_TRUE(legacy.info.checksum.empty());
  EXPECT_EQ(legacy.info.network.width, m.info.network.width);
}

TEST(Checkpoints, AnArchitectureOutOfRangeIsRefusedNamingTheFile) {
  TempDir dir;
  Trainer t(tiny(), quick(1, 1), synthetic());
  t.save(dir / "m.pt");
  torch::serialize::InputArchive in;
  in.load_from((dir / "m.pt").string());
  c10::IValue meta;
  in.read("meta", meta);
  std::string text = meta.toStringRef();
  const auto at = text.find("width=16");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 8, "width=1000000000");  // once asked for 512 GB
  torch::serialize::OutputArchive out;
  out.write("meta", c10::IValue(text));
  out.save_to((dir / "wide.pt").string());
  expect_error<ModelError>([&] { load_model(dir / "wide.pt"); }, {"wide.pt", "width is 1000000000"});
  EXPECT_THROW(decode_checkpoint_info("format=tstn-checkpoint\nschema=1\nnum_vertices=99999999999\n", "x.pt"), ModelError);
}

// Issue 29, defect 9: a step of -9223372036854775807 reached libtorch as an "internal error".
TEST(Checkpoints, ATrainingPositionOutOfRangeIsDamage) {
  CheckpointInfo info;
  info.network = tiny();
  info.network.num_vertices = 40;
  for (const char* bad : {"step=-9223372036854775807", "step=9223372036854775807", "epoch=-3"}) {
    std::string text = encode_checkpoint_info(info);
    const std::string key = std::string(bad).substr(0, std::string(bad).find('=') + 1);
    const auto at = text.find(key);
    ASSERT_NE(at, std::string::npos);
    text.replace(at, text.find('\n', at) - at, bad);
    expect_error<ModelError>([&] { decode_checkpoint_info(text, "m.pt"); }, {"m.pt", "out of range"});
  }
}

// Review of issue 29: the body is echoed as a --body argument, so a body no command line could give
// (control characters, or 5,000 characters) is damage, not something to print.
TEST(Checkpoints, ABodyThatCouldNotBeAnArgumentIsDamage) {
  CheckpointInfo info;
  info.network = tiny();
  info.network.num_vertices = 40;
  info.body = "procedural:1000";
  EXPECT_EQ(decode_checkpoint_info(encode_checkpoint_info(info), "m.pt").body, "procedural:1000");
  info.body = "makehuman:" + std::string(4086, 'a');  // 4,096 characters: the longest kept
  EXPECT_EQ(decode_checkpoint_info(encode_checkpoint_info(info), "m.pt").body.size(), 4096u);
  for (const std::string& bad : {std::string("procedural\x01\x1b[2J"), "makehuman:" + std::string(4087, 'a')}) {
    info.body = bad;
    expect_error<ModelError>([&] { decode_checkpoint_info(encode_checkpoint_info(info), "m.pt"); },
                             {"m.pt", "the checkpoint's body"});
  }
}

// A two-joint rig on the icosphere of synthetic(): the lower half on the root, the upper on joint 1.
SkinningRig sphere_rig() {
  const geometry::Mesh base = geometry::make_icosphere(1, 0.5);
  SkinningRig rig;
  rig.parents = {-1, 0};
  rig.template_rest = base.V;
  rig.weights = Eigen::MatrixXd::Zero(base.V.rows(), 2);
  rig.joint_regressor = Eigen::MatrixXd::Zero(2, base.V.rows());
  for (Eigen::Index v = 0; v < base.V.rows(); ++v) {
    const int j = base.V(v, 1) > 0 ? 1 : 0;
    rig.weights(v, j) = 1;
  }
  for (int j = 0; j < 2; ++j) rig.joint_regressor.row(j) = rig.weights.col(j).transpose() / rig.weights.col(j).sum();
  return rig;
}

TEST(Checkpoints, ASkinnedGeneratorKeepsItsRigThroughTrainingCheckpointsAndExports) {
  TempDir dir;
  const auto data = synthetic(1);
  NetworkOptions o = tiny(1);
  o.temporal = Temporal::kNone;
  o.decoder = DecoderKind::kMlp;
  o.output = OutputKind::kSkinned;
  o.num_joints = 2;
  {
    Trainer unset(o, quick(1, 1), data);
    expect_error<InvalidInput>([&] { unset.step(); }, {"no rig"});
  }
  Trainer t(o, quick(1, 3), data);
  t.generator()->set_rig(sphere_rig());
  t.run({}, {});
  t.save(dir / "train.pt");
  LoadedModel exported;
  exported.info.network = t.network();
  exported.generator = t.generator();
  exported.faces = data->faces();
  save_model(exported, dir / "ship.pt");
  const Example e = data->get(geometry::Split::kValidation, 0);
  torch::NoGradGuard no_grad;
  const auto expected = t.generator()->forward(e.pose.unsqueeze(0), e.identity.unsqueeze(0));
  EXPECT_EQ(t.generator()->rig().parents, (std::vector<int>{-1, 0}));
  LoadedModel m = load_model(dir / "ship.pt");
  EXPECT_EQ(m.info.network.num_joints, 2);
  EXPECT_EQ(m.generator->rig().parents, (std::vector<int>{-1, 0}));
  EXPECT_TRUE(m.generator->rig().weights.isApprox(sphere_rig().weights));
  EXPECT_TRUE(torch::allclose(m.generator->forward(e.pose.unsqueeze(0), e.identity.unsqueeze(0)), expected, 1e-6, 1e-7));
  // A resumed trainer gets the rig from its checkpoint without set_rig.
  Trainer r(o, quick(2, 3), data);
  r.resume(dir / "train.pt");
  EXPECT_TRUE(torch::allclose(r.generator()->forward(e.pose.unsqueeze(0), e.identity.unsqueeze(0)), expected, 1e-6, 1e-7));
}

// --given-rest: a carry_source model trained on each example's true source rest (Example::
// source_rest, the source's frame 0 in MemoryExamples) rather than its estimate. Its validation
// RMSD is that of the forward given the rest, not the estimate's, and a step trains it.
TEST(Trainer, AGivenRestModelIsTrainedAndValidatedOnTheSourcesTrueRest) {
  SkinningRig rig = test::ring_rig(24);
  rig.shape_basis = Eigen::MatrixXd::Identity(216, 4);
  std::vector<torch::Tensor> sequences;
  for (int i = 0; i < 2; ++i) {
    std::vector<torch::Tensor> frames;
    for (int t = 0; t < 4; ++t) {
      geometry::Vertices V = rig.template_rest * (1.0 + 0.15 * i);
      V(0, 0) += 0.04 * i;  // a rest off the basis's span for identity 1: the estimate cannot hold it
      for (int p = 0; t > 0 && p < 3; ++p) {
        const Eigen::Matrix3d R = Eigen::AngleAxisd(0.15 * t + 0.2 * p, Eigen::Vector3d(0.2, 1.0, 0.3 * p).normalized())
                                      .toRotationMatrix();
        V.middleRows(24 * p, 24) = (V.middleRows(24 * p, 24) * R.transpose()).eval();
      }
      frames.push_back(to_tensor(V));
    }
    sequences.push_back(torch::stack(frames));
  }
  const std::vector<MemoryExamples::Item> items = {{1, 0, 2}, {0, 1, 3}};
  geometry::Faces F(1, 3);
  F.row(0) << 0, 1, 2;
  const auto data = std::make_shared<MemoryExamples>(F, sequences, 1, items, items);
  NetworkOptions o = test::skinned_options(72, 3, Temporal::kNone, 1);
  o.carry_source = true;
  o.shape_components = 4;
  o.given_source_rest = true;
  torch::manual_seed(2);
  Trainer t(o, quick(1, 2), data);
  t.generator()->set_rig(rig);
  double given = 0, estimated = 0;
  {
    torch::NoGradGuard no_grad;
    t.generator()->eval();
    for (std::size_t k = 0; k < items.size(); ++k) {
      const Example e = data->get(geometry::Split::kValidation, k);
      const auto pose = e.pose.unsqueeze(0), id = e.identity.unsqueeze(0), target = e.target.unsqueeze(0);
      const auto rmsd = [&](const torch::Tensor& p) { return (p - target).pow(2).sum(-1).mean(-1).sqrt().mean().item<double>(); };
      EXPECT_TRUE(torch::allclose(e.source_rest, centre_frames(sequences[items[k].source][0])));
      given += rmsd(t.generator()->forward(pose, id, e.source_rest.unsqueeze(0))) / 2;
      estimated += rmsd(t.generator()->forward(pose, id)) / 2;
    }
  }
  EXPECT_NEAR(t.validate(2).first, given, 1e-7);
  EXPECT_GT(std::abs(given - estimated), 1e-5);
  const StepLosses first = t.step();
  EXPECT_TRUE(std::isfinite(first.reconstruction));
  EXPECT_GT(first.reconstruction, 0.0);
  // The flag is part of the architecture: a checkpoint of the other kind is refused on resume.
  TempDir dir;
  t.save(dir / "given.pt");
  o.given_source_rest = false;
  Trainer other(o, quick(1, 2), data);
  expect_error<ModelError>([&] { other.resume(dir / "given.pt"); }, {"given_source_rest"});
}

TEST(Trainer, NonFiniteDataStopsTrainingBeforeTheModelChanges) {
  // Examples with one NaN coordinate in the source of every window.
  const geometry::Mesh base = geometry::make_icosphere(1, 0.5);
  std::vector<torch::Tensor> sequences;
  for (int i = 0; i < 4; ++i) {
    torch::Tensor s = torch::zeros({12, 42, 3});
    s.index_put_({0, 0, 0}, std::nan(""));
    sequences.push_back(s + to_tensor(base.V));
  }
  std::vector<MemoryExamples::Item> items = {{0, 1, 0}};
  auto bad = std::make_shared<MemoryExamples>(base.F, sequences, 4, items, items);
  Trainer t(tiny(), quick(1, 2), bad);
  const auto before = t.parameter_checksum();
  expect_error<InvalidInput>([&] { t.step(); }, {"training step 1 hold NaN or infinite coordinates"});
  EXPECT_EQ(t.parameter_checksum(), before);
  EXPECT_EQ(t.steps_taken(), 0);
}

TEST(Checkpoints, TheFacesTensorIsCheckedBeforeItIsUsed) {
  TempDir dir;
  Trainer t(tiny(), quick(1, 1), synthetic());
  t.save(dir / "m.pt");
  const torch::Tensor faces = to_tensor(load_model(dir / "m.pt").faces);  // (80, 3) int
  write_with_faces(dir / "m.pt", faces.reshape({2, -1}), dir / "reshaped.pt");  // once a heap overflow
  expect_error<ModelError>([&] { load_model(dir / "reshaped.pt"); }, {"reshaped.pt", "shape [2, 120]", "(#F, 3)"});
  write_with_faces(dir / "m.pt", faces + 1000, dir / "outside.pt");
  expect_error<ModelError>([&] { load_model(dir / "outside.pt"); }, {"outside.pt", "42-vertex template"});
  write_with_faces(dir / "m.pt", faces.to(torch::kFloat32), dir / "float.pt");
  expect_error<ModelError>([&] { load_model(dir / "float.pt"); }, {"float.pt", "not integer"});
  write_with_faces(dir / "m.pt", faces, dir / "same.pt");
  EXPECT_EQ(load_model(dir / "same.pt").faces, load_model(dir / "m.pt").faces);
}

}  // namespace
}  // namespace tstn::network
