// A CI-sized training run on a tiny procedural dataset: the network must beat the identity mesh
// copied unchanged on the validation split.
#include <gtest/gtest.h>

#include <torch/torch.h>

#include <cmath>
#include <cstring>

#include "test_support.h"
#include "small_dataset.h"
#include "tstn/geometry/core/error.h"
#include "tstn/geometry/dataset/dataset.h"
#include "tstn/network/dataset/dataset_examples.h"
#include "tstn/network/model/runtime.h"
#include "tstn/network/training/trainer.h"

namespace tstn::network {
namespace {

TEST(TrainingOnData, BeatsCopyingTheIdentityOnValidation) {
  configure_cpu_runtime(0);
  test::TempDir dir;
  geometry::DatasetPlanOptions plan = test::small_plan(4, 2, {"walk", "squat"}, 12);
  plan.dynamics = true;
  geometry::generate_dataset(geometry::plan_dataset(plan), dir / "ds");
  auto data = std::make_shared<DatasetExamples>(dir / "ds");
  ASSERT_GT(data->size(geometry::Split::kValidation), 0u);

  // The baseline: the identity as it is, against every target frame.
  double copy = 0;
  const std::size_t n = data->size(geometry::Split::kValidation);
  const std::size_t k = std::min<std::size_t>(32, n);
  for (std::size_t i = 0; i < k; ++i) {
    const Example e = data->get(geometry::Split::kValidation, i * n / k);
    copy += (e.identity.unsqueeze(0) - e.target).pow(2).sum(-1).mean(-1).sqrt().mean().item<double>();
  }
  copy /= static_cast<double>(k);

  NetworkOptions net;
  net.width = 32;
  net.global_hidden = 64;
  net.lstm_hidden = 32;
  net.lstm_layers = 1;
  TrainOptions train;
  train.epochs = 1;
  train.steps_per_epoch = 300;
  train.validation_examples = 32;
  Trainer trainer(net, train, data);
  trainer.run({}, {});
  const double rmsd = trainer.validate(32).first;
  EXPECT_LT(rmsd, copy) << "network " << rmsd << " m, identity copied " << copy << " m";
}

TEST(TrainingOnData, ADamagedFrameIsRefusedBeforeTraining) {
  test::TempDir dir;
  const geometry::DatasetPlanOptions plan = test::small_plan(2, 1, {"walk"}, 4);
  geometry::generate_dataset(geometry::plan_dataset(plan), dir / "ds");
  const auto seq = dir / "ds" / "seq" / "train00_walk.f32";
  std::string bytes = test::read_text(seq);
  const float nan = std::nanf("");
  std::memcpy(&bytes[12], &nan, 4);  // one coordinate NaN, the size unchanged: once trained on, "val RMSD nan"
  test::write_text(seq, bytes);
  test::expect_error<ModelError>([&] { DatasetExamples examples(dir / "ds"); }, {"train00_walk.f32", "checksum"});
}

TEST(TrainingOnData, TheSelectionSplitIsCarvedFromTrainingSubjects) {
  test::TempDir dir;
  const geometry::DatasetPlanOptions plan = test::small_plan(2, 1, {"walk", "squat", "wave"}, 6, "procedural:500");
  geometry::DatasetSpec spec = geometry::plan_dataset(plan);
  // Named as CMU captures: subject 7 has two of the three training motions, subject 3 one.
  const std::vector<std::string> names = {"07_01", "07_02", "03_01"};
  int next = 0;
  for (auto& m : spec.motions) {
    if (m.split == geometry::Split::kTrain) m.name = names.at(static_cast<std::size_t>(next++));
  }
  ASSERT_EQ(next, 3);
  geometry::generate_dataset(spec, dir / "ds");
  DatasetExampleOptions o;
  o.window = 2;
  const DatasetExamples all(dir / "ds", o);
  const std::size_t per_motion = all.size(geometry::Split::kTrain) / 3;
  ASSERT_GT(per_motion, 0u);
  o.selection_subjects = {7};
  const DatasetExamples seven(dir / "ds", o);
  EXPECT_EQ(seven.size(geometry::Split::kValidation), 2 * per_motion);
  EXPECT_EQ(seven.size(geometry::Split::kTrain), per_motion);
  o.selection_subjects = {3, 99};
  const DatasetExamples three(dir / "ds", o);
  EXPECT_EQ(three.size(geometry::Split::kValidation), per_motion);
  EXPECT_EQ(three.size(geometry::Split::kTrain), 2 * per_motion);
  // A selection window is a training motion's frames, never a Val motion's.
  const Example e = three.get(geometry::Split::kValidation, 0);
  const auto& reader = three.reader();
  const int motion = reader.motions(geometry::Split::kTrain).at(2);
  const int source = reader.performers(motion).at(0);
  const auto expected = centre_frames(torch::from_blob(const_cast<float*>(reader.frames(source, motion, 0, 2)),
                                                       {2, reader.num_vertices(), 3}, torch::kFloat32).clone());
  EXPECT_TRUE(torch::allclose(e.pose, expected));
  o.selection_subjects = {99};
  test::expect_error<InvalidInput>([&] { DatasetExamples none(dir / "ds", o); }, {"no training motion", "selection"});
  o.selection_subjects = {3, 7};
  test::expect_error<InvalidInput>([&] { DatasetExamples every(dir / "ds", o); }, {"every training motion"});
}

}  // namespace
}  // namespace tstn::network
