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
#include "tstn/network/dataset/body_rig.h"
#include "tstn/network/dataset/dataset_examples.h"
#include "tstn/network/model/runtime.h"
#include "tstn/network/training/trainer.h"

namespace tstn::network {
namespace {

// The yardstick every learned method must beat is copying the pose source (issue 30: this test once
// asked only to beat copying the identity, which pose-copy also beats). The structured generator
// the shipped models use, trained briefly, must beat it on Val.
TEST(TrainingOnData, BeatsCopyingThePoseOnValidation) {
  configure_cpu_runtime(0);
  test::TempDir dir;
  geometry::DatasetPlanOptions plan = test::small_plan(4, 2, {"walk", "squat"}, 12);
  plan.dynamics = true;
  geometry::generate_dataset(geometry::plan_dataset(plan), dir / "ds");
  DatasetExampleOptions examples;
  examples.window = 1;
  examples.rest_identity = true;
  auto data = std::make_shared<DatasetExamples>(dir / "ds", examples);
  ASSERT_GT(data->size(geometry::Split::kValidation), 0u);

  // The baselines on the examples Trainer::validate uses: the pose frame, and the identity as it is.
  double pose_copy = 0, identity_copy = 0;
  const std::size_t n = data->size(geometry::Split::kValidation);
  const std::size_t k = std::min<std::size_t>(32, n);
  const auto rmsd_of = [](const torch::Tensor& a, const torch::Tensor& b) {
    return (a - b).pow(2).sum(-1).mean(-1).sqrt().mean().item<double>();
  };
  for (std::size_t i = 0; i < k; ++i) {
    const Example e = data->get(geometry::Split::kValidation, i * n / k);
    pose_copy += rmsd_of(e.pose, e.target);
    identity_copy += rmsd_of(e.identity.unsqueeze(0), e.target);
  }
  pose_copy /= static_cast<double>(k);
  identity_copy /= static_cast<double>(k);

  NetworkOptions net;
  net.window = 1;
  net.temporal = Temporal::kNone;
  net.width = 32;
  net.decoder = DecoderKind::kMlp;
  net.output = OutputKind::kSkinned;
  net.carry_source = true;
  net.num_vertices = static_cast<int>(data->num_vertices());
  const SkinningRig rig = dataset_rig(data->reader());
  net.num_joints = rig.num_joints();
  net.shape_components = static_cast<int>(rig.shape_basis.cols());
  TrainOptions train;
  train.epochs = 1;
  train.steps_per_epoch = 300;
  train.batch = 8;
  train.validation_examples = 32;
  train.schedule = LrSchedule::kCosine;
  train.warmup_steps = 30;
  train.weights.intrinsic = train.weights.extrinsic = train.weights.adversarial = 0;
  Trainer trainer(net, train, data);
  trainer.generator()->set_rig(rig);
  trainer.run({}, {});
  const double rmsd = trainer.validate(32).first;
  EXPECT_LT(rmsd, pose_copy) << "network " << rmsd << " m, pose copied " << pose_copy << " m";
  EXPECT_LT(pose_copy, identity_copy);  // the weaker yardstick, for the record
  std::cout << "[ note ] Val RMSD: network " << rmsd << " m, pose-copy " << pose_copy << " m, identity-copy "
            << identity_copy << " m\n";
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
