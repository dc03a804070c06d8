#include <gtest/gtest.h>

#include <torch/torch.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "network_fixtures.h"
#include "test_support.h"
#include "tstn/geometry/core/error.h"
#include "tstn/network/model/checkpoint.h"
#include "tstn/network/session/training_session.h"

namespace tstn::network {
namespace {

using test::expect_error;
using test::quick;
using test::synthetic;
using test::TempDir;
using test::tiny;

std::vector<nlohmann::json> read_log(const std::filesystem::path& path) {
  std::vector<nlohmann::json> lines;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) lines.push_back(nlohmann::json::parse(line));
  return lines;
}

// A rank that is not the leader, in a group of two whose averages are its own values.
class FollowerGroup final : public ProcessGroup {
 public:
  int rank() const override { return 1; }
  int world_size() const override { return 2; }
  void average_gradients(const std::vector<torch::Tensor>&) override {}
  std::vector<double> average(const std::vector<double>& v) override { return v; }
  void broadcast(const std::vector<torch::Tensor>&) override { ++broadcasts; }
  void barrier() override { ++barriers; }
  double allreduce_seconds() const override { return 0; }
  std::int64_t allreduce_calls() const override { return 0; }
  int broadcasts = 0, barriers = 0;
};

TEST(TrainingSession, WritesACheckpointAndOneLogLinePerEpoch) {
  TempDir dir;
  Trainer trainer(tiny(), quick(3, 2), synthetic());
  TrainingSessionOptions o;
  o.checkpoint = dir / "m.pt";
  TrainingSession session(trainer, o);
  EXPECT_EQ(session.log_path(), dir / "m.pt.jsonl");
  int epochs_seen = 0, steps_seen = 0;
  const auto result = session.run([&](const StepLosses&) { ++steps_seen; }, [&](const EpochReport&) { ++epochs_seen; });
  EXPECT_EQ(epochs_seen, 3);
  EXPECT_EQ(steps_seen, 6);
  EXPECT_EQ(result.epochs_done, 3);
  EXPECT_EQ(result.steps_taken, 6);
  EXPECT_EQ(result.steps_this_run, 6);
  EXPECT_TRUE(result.leader);
  const auto log = read_log(result.log);
  ASSERT_EQ(log.size(), 3u);
  for (int e = 0; e < 3; ++e) {
    EXPECT_EQ(log[static_cast<std::size_t>(e)]["epoch"], e + 1);
    EXPECT_EQ(log[static_cast<std::size_t>(e)]["step"], 2 * (e + 1));
    EXPECT_GT(log[static_cast<std::size_t>(e)]["loss_rec"].get<double>(), 0.0);
  }
  EXPECT_EQ(load_model(o.checkpoint).info.epoch, 3);
}

TEST(TrainingSession, ResumeContinuesTheRunAndItsLogExactly) {
  TempDir dir;
  TrainingSessionOptions whole;
  whole.checkpoint = dir / "whole.pt";
  {
    Trainer trainer(tiny(), quick(4, 2), synthetic());
    TrainingSession(trainer, whole).run();
  }
  TrainingSessionOptions part;
  part.checkpoint = dir / "part.pt";
  {
    Trainer trainer(tiny(), quick(2, 2), synthetic());
    TrainingSession(trainer, part).run();
  }
  // A stale line beyond the checkpoint (as a crash between log and checkpoint would leave) is dropped.
  { std::ofstream(dir / "part.pt.jsonl", std::ios::app) << "{\"epoch\": 99}\n"; }
  part.resume = true;
  Trainer trainer(tiny(), quick(4, 2), synthetic());
  const auto result = TrainingSession(trainer, part).run();
  EXPECT_EQ(result.steps_this_run, 4);
  const auto a = read_log(dir / "whole.pt.jsonl"), b = read_log(dir / "part.pt.jsonl");
  ASSERT_EQ(a.size(), 4u);
  ASSERT_EQ(b.size(), 4u);
  for (std::size_t e = 0; e < 4; ++e) {
    for (const char* key : {"epoch", "step", "loss_rec", "loss_int", "loss_ext", "loss_adv", "loss_d", "val_rmsd"}) {
      EXPECT_EQ(a[e][key], b[e][key]) << "epoch " << e + 1 << " " << key;
    }
  }
}

TEST(TrainingSession, CheckpointsAtItsCadenceAndAtTheEnd) {
  TempDir dir;
  Trainer trainer(tiny(), quick(3, 1), synthetic());
  TrainingSessionOptions o;
  o.checkpoint = dir / "m.pt";
  o.checkpoint_every = 2;
  std::vector<int> checkpoint_epoch;
  TrainingSession(trainer, o).run({}, [&](const EpochReport&) {
    checkpoint_epoch.push_back(std::filesystem::exists(o.checkpoint) ? load_model(o.checkpoint).info.epoch : 0);
  });
  EXPECT_EQ(checkpoint_epoch, (std::vector<int>{0, 2, 3}));
  EXPECT_EQ(read_log(dir / "m.pt.jsonl").size(), 3u);  // the log runs every epoch
}

TEST(TrainingSession, OnlyTheLeaderWritesAndEveryRankMeetsAtTheEnd) {
  TempDir dir;
  Trainer trainer(tiny(), quick(2, 1), synthetic());
  auto group = std::make_shared<FollowerGroup>();
  TrainingSessionOptions o;
  o.checkpoint = dir / "m.pt";
  o.export_model = dir / "ship.pt";
  TrainingSession session(trainer, o, group);
  EXPECT_FALSE(session.leader());
  const auto result = session.run();
  EXPECT_FALSE(result.leader);
  EXPECT_EQ(result.epochs_done, 2);
  EXPECT_EQ(group->broadcasts, 1);  // rank 0's parameters, once, before training
  EXPECT_EQ(group->barriers, 1);
  EXPECT_FALSE(std::filesystem::exists(o.checkpoint));
  EXPECT_FALSE(std::filesystem::exists(dir / "m.pt.jsonl"));
  EXPECT_FALSE(std::filesystem::exists(o.export_model));
}

TEST(TrainingSession, ExportsAnInferenceOnlyModel) {
  TempDir dir;
  Trainer trainer(tiny(), quick(1, 1), synthetic());
  TrainingSessionOptions o;
  o.checkpoint = dir / "m.pt";
  o.export_model = dir / "ship.pt";
  TrainingSession(trainer, o).run();
  EXPECT_EQ(load_model(o.export_model).info.epoch, 1);
  Trainer again(tiny(), quick(2, 1), synthetic());
  expect_error<ModelError>([&] { again.resume(o.export_model); }, {"inference-only"});
}

TEST(TrainingSession, BadPathsAndCadenceAreRefusedBeforeTraining) {
  TempDir dir;
  Trainer trainer(tiny(), quick(1, 1), synthetic());
  TrainingSessionOptions o;
  o.checkpoint = dir / "missing" / "m.pt";
  expect_error<IoError>([&] { TrainingSession(trainer, o); }, {"folder of the checkpoint", "missing"});
  o.checkpoint = dir / "m.pt";
  o.log = dir / "nowhere" / "log.jsonl";
  expect_error<IoError>([&] { TrainingSession(trainer, o); }, {"folder of the log"});
  o.log.clear();
  o.checkpoint_every = 0;
  expect_error<InvalidInput>([&] { TrainingSession(trainer, o); }, {"cadence"});
  EXPECT_EQ(trainer.steps_taken(), 0);
  expect_error<InvalidInput>([&] { TrainingSession(trainer, TrainingSessionOptions{}); }, {"checkpoint path"});
}

TEST(EpochLogLine, IsOneJsonObjectWithTheReportsFigures) {
  EpochReport r;
  r.epoch = 7;
  r.mean.reconstruction = 0.123456789123;
  r.validation_rmsd = 0.05;
  r.seconds = 1.5;
  const auto j = nlohmann::json::parse(epoch_log_line(r, 70));
  EXPECT_EQ(j["epoch"], 7);
  EXPECT_EQ(j["step"], 70);
  EXPECT_DOUBLE_EQ(j["loss_rec"].get<double>(), 0.123456789);  // nine significant digits
  EXPECT_DOUBLE_EQ(j["val_rmsd"].get<double>(), 0.05);
  EXPECT_DOUBLE_EQ(j["seconds"].get<double>(), 1.5);
}

}  // namespace
}  // namespace tstn::network
