// The TransferMethod interface and its registry.
#include <gtest/gtest.h>

#include <algorithm>

#include "tstn/geometry/baselines/deformation_transfer.h"
#include "tstn/geometry/bodies/load_body_model.h"
#include "tstn/geometry/bodies/procedural_body.h"
#include "tstn/evaluation/metrics/rmsd.h"
#include "tstn/geometry/core/error.h"
#include "tstn/geometry/mesh/centroid.h"
#include "tstn/methods/default_model.h"
#include "tstn/methods/registry.h"
#include "tstn/network/inference/inference.h"
#include "tstn/network/model/checkpoint.h"
#include "tstn/network/training/trainer.h"
#include "planted_hand.h"
#include "test_support.h"

namespace tstn {
namespace {
using test::expect_error;

const geometry::ProceduralBody& body() {
  static const geometry::ProceduralBody b(geometry::ProceduralBodyOptions{600});
  return b;
}

Eigen::VectorXd beta(double girth) {
  Eigen::VectorXd b = Eigen::VectorXd::Zero(geometry::ProceduralBody::kNumParameters);
  b(geometry::ProceduralBody::kGirth) = girth;
  return b;
}

geometry::MeshSequence motion(const Eigen::VectorXd& b, int frames) {
  geometry::MeshSequence m;
  m.F = body().faces();
  for (int t = 0; t < frames; ++t) m.frames.push_back(body().posed_vertices(b, test::shoulder_down(body(), 10.0 * t)));
  return m;
}

// The mean over frames of the RMSD after moving each frame onto the truth's centroid, as the
// benchmark measures it.
double aligned_rmsd(const geometry::MeshSequence& truth, const geometry::MeshSequence& prediction) {
  return eval::rmsd(truth, geometry::align_centroids(truth, prediction)).mean;
}

MethodOptions with_parts() {
  MethodOptions o;
  o.part_labels = body().part_labels();
  o.part_parents = body().skeleton().parents;
  return o;
}

TEST(Methods, EveryRegisteredNameIsReachable) {
  EXPECT_EQ(method_names(), (std::vector<std::string>{"tstn", "npt", "dt", "cpst", "pose-copy", "identity-copy"}));
  for (const auto& name : method_names()) {
    const TransferMethod::Ptr m = create_method(name, with_parts());
    ASSERT_TRUE(m);
    EXPECT_EQ(m->name(), name);
    EXPECT_FALSE(m->prepared());
    EXPECT_EQ(m->needs_source_rest(), name == "dt" || name == "cpst");
  }
  const std::string message = expect_error<InvalidInput>([] { create_method("nope"); }, {"unknown method \"nope\""});
  for (const auto& name : method_names()) EXPECT_NE(message.find(name), std::string::npos) << message;
  EXPECT_EQ(create_method_from_spec("tstn:some.pt")->name(), "tstn");
}

// The yardsticks copy one input unchanged, starting on the identity's centroid.
TEST(Methods, CopyYardsticksCopyTheirInputAndFollowTheMotion) {
  const geometry::Mesh identity = body().rest_mesh(beta(1.2));
  geometry::MeshSequence m = motion(beta(0.0), 3);
  for (std::size_t t = 0; t < m.frames.size(); ++t) m.frames[t].col(0).array() += 0.5 * static_cast<double>(t);
  const auto c = [](const geometry::Vertices& V) { return Eigen::RowVector3d(V.colwise().mean()); };
  const geometry::MeshSequence pose = create_method("pose-copy")->transfer(identity, m).sequence;
  const geometry::MeshSequence shape = create_method("identity-copy")->transfer(identity, m).sequence;
  ASSERT_EQ(pose.num_frames(), 3);
  ASSERT_EQ(shape.num_frames(), 3);
  for (std::size_t t = 0; t < 3; ++t) {
    EXPECT_LT(((pose.frames[t].rowwise() - c(pose.frames[t])) - (m.frames[t].rowwise() - c(m.frames[t]))).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT(((shape.frames[t].rowwise() - c(shape.frames[t])) - (identity.V.rowwise() - c(identity.V))).cwiseAbs().maxCoeff(), 1e-12);
    const Eigen::RowVector3d travelled = c(m.frames[t]) - c(m.frames[0]);
    EXPECT_LT((c(pose.frames[t]) - c(identity.V) - travelled).norm(), 1e-12);
    EXPECT_LT((c(shape.frames[t]) - c(identity.V) - travelled).norm(), 1e-12);
  }
  EXPECT_EQ(pose.F, m.F);
  EXPECT_EQ(shape.F, identity.F);
  EXPECT_TRUE(method_info("identity-copy").needs_rest_identity);
  EXPECT_TRUE(method_info("pose-copy").is_yardstick);
}

TEST(Methods, DeformationTransferThroughTheInterfaceEqualsTheCore) {
  const geometry::Mesh source = body().rest_mesh(beta(0.0));
  const geometry::Mesh target = body().rest_mesh(beta(1.2));
  const geometry::MeshSequence m = motion(beta(0.0), 3);
  auto dt = create_method("dt");
  expect_error<InvalidInput>([&] { dt->transfer(target, m); }, {"dt needs the source body's rest mesh"});
  dt->set_source_rest(source);
  const TransferResult r = dt->transfer(target, m);
  EXPECT_TRUE(dt->prepared());
  ASSERT_EQ(r.sequence.num_frames(), 3);
  EXPECT_EQ(r.timings.frame_seconds.size(), 3u);
  EXPECT_GT(r.timings.prepare_seconds, 0.0);  // the factorisation
  const geometry::DeformationTransferSolver core(source, target.V);
  for (int t = 0; t < 3; ++t) EXPECT_EQ(r.sequence.frames[static_cast<std::size_t>(t)], core.transfer(m.frames[static_cast<std::size_t>(t)]));
  EXPECT_EQ(r.sequence.F, source.F);
  // The same identity again reuses the factorisation.
  EXPECT_EQ(dt->transfer(target, m).timings.prepare_seconds, 0.0);
  // Progress comes frame by frame, up to the whole; a callback that throws ends the transfer.
  std::vector<std::pair<std::size_t, std::size_t>> calls;
  dt->set_progress([&calls](std::size_t done, std::size_t total) { calls.emplace_back(done, total); });
  dt->transfer(target, m);
  EXPECT_EQ(calls, (std::vector<std::pair<std::size_t, std::size_t>>{{1, 3}, {2, 3}, {3, 3}}));
  dt->set_progress([](std::size_t done, std::size_t) {
    if (done == 2) throw InvalidInput("stopped by the caller");
  });
  expect_error<InvalidInput>([&] { dt->transfer(target, m); }, {"stopped by the caller"});
}

TEST(Methods, InputIsValidatedBeforeTheMethodRuns) {
  auto dt = create_method("dt");
  dt->set_source_rest(body().rest_mesh(beta(0.0)));
  const geometry::Mesh target = body().rest_mesh(beta(1.0));
  geometry::MeshSequence m = motion(beta(0.0), 2);
  geometry::Mesh small = target;
  small.V = target.V.topRows(10);
  expect_error<InvalidInput>([&] { dt->transfer(small, m); }, {"identity has 10 vertices", std::to_string(m.num_vertices())});
  m.frames[1] = m.frames[1].topRows(20);
  const std::string e = expect_error<InvalidInput>([&] { dt->transfer(target, m); }, {"20 vertices"});
  EXPECT_NE(e.find("frame 1"), std::string::npos) << e;
  expect_error<InvalidInput>([&] { dt->transfer(target, geometry::MeshSequence{}); }, {"no frames"});
  auto cpst = create_method("cpst");
  cpst->set_source_rest(body().rest_mesh(beta(0.0)));
  expect_error<InvalidInput>([&] { cpst->transfer(target, motion(beta(0.0), 1)); }, {"body parts"});
}

TEST(Methods, ContactPreservingTransferBeatsPoseCopy) {
  auto cpst = create_method("cpst", with_parts());
  cpst->set_source_rest(body().rest_mesh(beta(0.0)));
  const geometry::MeshSequence source = motion(beta(0.0), 3), truth = motion(beta(-1.5), 3);
  const TransferResult r = cpst->transfer(body().rest_mesh(beta(-1.5)), source);
  ASSERT_EQ(r.sequence.num_frames(), 3);
  EXPECT_TRUE(r.sequence.frames[2].allFinite());
  // The truth is the target posed by the same skinning, which deformation transfer all but
  // reproduces; copying the pose keeps the source's girth.
  const double copied = aligned_rmsd(truth, source), transferred = aligned_rmsd(truth, r.sequence);
  EXPECT_GT(copied, 0.005);
  EXPECT_LT(transferred, 0.05 * copied) << transferred << " m against pose-copy's " << copied;
}

TEST(Methods, ShippedModelsAreMatchedByBodyKindResolutionAndDecimation) {
  EXPECT_TRUE(same_body("procedural", 0, "procedural:2000", 0));  // the default resolution
  EXPECT_FALSE(same_body("procedural", 0, "procedural:3000", 0));
  EXPECT_TRUE(same_body("makehuman:/one/machine/makehuman", 2000, "makehuman:../another/makehuman", 2000));
  EXPECT_FALSE(same_body("makehuman:/a", 2000, "makehuman:/a", 0));
  EXPECT_FALSE(same_body("makehuman:/a", 0, "smpl:/a", 0));
  const auto models = shipped_model_paths();
  ASSERT_FALSE(models.empty());
  EXPECT_NE(std::find(models.begin(), models.end(), default_model_path()), models.end());
  for (const auto& m : models) EXPECT_EQ(m.extension(), ".pt") << m;
  // resolve_model: a given model wins; else the shipped model of the named body, or the default.
  EXPECT_EQ(resolve_model("/some/where.pt", "procedural:3000", 0), "/some/where.pt");
  EXPECT_EQ(resolve_model("", "", 0), default_model_path().string());
  for (const auto& m : models) {
    const ModelBody trained = model_body(m.string());
    EXPECT_EQ(resolve_model("", trained.spec, trained.decimate), m.string()) << trained.spec;
  }
  expect_error<InvalidInput>([] { resolve_model("", "procedural:3000", 0); },
                             {"no shipped model was trained on the body procedural:3000", "tstn-procedural.pt: --body"});
}

TEST(Methods, NetworksLoadTheirModels) {
  const std::filesystem::path shipped = default_model_path();
  ASSERT_FALSE(shipped.empty()) << "the shipped model was not found";
  auto tstn = create_method("tstn");
  tstn->prepare();
  EXPECT_TRUE(tstn->prepared());
  // npt refuses a temporal model, naming what it found.
  test::TempDir dir;
  network::LoadedModel temporal;
  network::NetworkOptions& o = temporal.info.network;
  o.window = 4;  // E_t global by default
  o.num_vertices = body().num_vertices();
  o.width = 16;
  o.global_hidden = 16;
  o.lstm_hidden = 8;
  o.lstm_layers = 1;
  temporal.generator = network::Generator(o);
  temporal.faces = body().faces();
  network::save_model(temporal, dir / "t4.pt");
  auto npt = create_method_from_spec("npt:" + (dir / "t4.pt").string());
  expect_error<ModelError>([&] { npt->prepare(); }, {"single-frame", "window 4"});
  expect_error<InvalidInput>([&] { create_method("npt")->prepare(); }, {"npt needs a model file"});
  // The shipped model's template is not this test's 600-vertex body: refused with both counts.
  const network::LoadedModel model = network::load_model(shipped);
  const geometry::Mesh identity = body().rest_mesh(beta(0.0));
  expect_error<InvalidInput>([&] { tstn->transfer(identity, motion(beta(0.0), 4)); },
                             {std::to_string(identity.num_vertices()), std::to_string(model.info.network.num_vertices)});
  const auto b = geometry::load_body_model(model.info.body, model.info.decimate);
  geometry::MeshSequence m;
  m.F = b->faces();
  for (int t = 0; t < 6; ++t) m.frames.push_back(b->posed_vertices(Eigen::VectorXd(), test::shoulder_down(*b, 5.0 * t)));
  // Progress for a network counts windows: T = 4 with stride 2 over 6 frames.
  std::vector<std::pair<std::size_t, std::size_t>> calls;
  tstn->set_progress([&calls](std::size_t done, std::size_t total) { calls.emplace_back(done, total); });
  const TransferResult r = tstn->transfer(b->rest_mesh(beta(1.5)), m);
  ASSERT_FALSE(calls.empty());
  EXPECT_EQ(calls.back().first, calls.back().second);
  for (std::size_t k = 1; k < calls.size(); ++k) {
    EXPECT_GT(calls[k].first, calls[k - 1].first);
    EXPECT_EQ(calls[k].second, calls[0].second);
  }
  EXPECT_GE(calls.back().second, 2u);
  EXPECT_EQ(r.sequence.num_frames(), 6);
  EXPECT_EQ(r.timings.frame_seconds.size(), 6u);
  // The shipped model on its own body: nearer the target posed by the same skinning than copying
  // the pose (3.5 against 15 mm when this was written).
  geometry::MeshSequence truth;
  truth.F = m.F;
  for (int t = 0; t < 6; ++t) truth.frames.push_back(b->posed_vertices(beta(1.5), test::shoulder_down(*b, 5.0 * t)));
  const double copied = aligned_rmsd(truth, m), transferred = aligned_rmsd(truth, r.sequence);
  EXPECT_GT(copied, 0.01);
  EXPECT_LT(transferred, 0.3 * copied) << transferred << " m against pose-copy's " << copied;

  // The source's rest, where known, is taken by a model trained on the true rest (given_source_rest)
  // in place of its estimate, and ignored by one trained on the estimate; estimate_source_rest
  // estimates it regardless.
  const auto max_apart = [](const geometry::MeshSequence& a, const geometry::MeshSequence& c) {
    double worst = 0;
    for (std::size_t t = 0; t < a.frames.size(); ++t) worst = std::max(worst, (a.frames[t] - c.frames[t]).cwiseAbs().maxCoeff());
    return worst;
  };
  auto told = create_method("tstn");
  told->prepare();
  EXPECT_EQ(told->uses_source_rest(), model.info.network.given_source_rest);
  told->set_source_rest(b->rest_mesh(Eigen::VectorXd()));
  const TransferResult with_rest = told->transfer(b->rest_mesh(beta(1.5)), m);
  MethodOptions estimating;
  estimating.estimate_source_rest = true;
  auto estimator = create_method("tstn", estimating);
  EXPECT_FALSE(estimator->uses_source_rest());
  estimator->set_source_rest(b->rest_mesh(Eigen::VectorXd()));
  EXPECT_LT(max_apart(estimator->transfer(b->rest_mesh(beta(1.5)), m).sequence, r.sequence), 1e-6);
  if (model.info.network.given_source_rest) {
    // The rest is what inference is given (the fitted one, r without it, was as near the truth when
    // this was written: 0.160 against 0.160 mm).
    network::InferenceOptions given;
    given.given_source_rest = b->rest_vertices(Eigen::VectorXd());
    const auto expected = network::transfer_sequence(model.generator, b->rest_vertices(beta(1.5)), m, given, &model.faces);
    EXPECT_LT(max_apart(with_rest.sequence, expected), 1e-6);
    EXPECT_GT(max_apart(expected, r.sequence), 1e-7);
    EXPECT_LT(aligned_rmsd(truth, with_rest.sequence), 0.3 * copied);
    // Each frame's pair estimate is not what such a model was trained on: refused.
    MethodOptions per_frame;
    per_frame.per_frame_rest = true;
    expect_error<InvalidInput>([&] { create_method("tstn", per_frame)->transfer(b->rest_mesh(beta(1.5)), m); },
                               {"true rest", "--per-frame-rest"});
  } else {
    EXPECT_LT(max_apart(with_rest.sequence, r.sequence), 1e-6);
  }
}

}  // namespace
}  // namespace tstn
