// The rig a skinned generator takes from its body model: libtorch's skinning with it gives the body
// model's own posing, and its joint regressor gives the body's joints from a rest mesh alone.
#include <gtest/gtest.h>

#include "test_support.h"

#include <random>

#include <torch/torch.h>

#include "tstn/geometry/bodies/joint_regressor.h"
#include "tstn/geometry/bodies/load_body_model.h"
#include "tstn/geometry/bodies/shape_basis.h"
#include "tstn/geometry/motion/motion_source.h"
#include "tstn/network/dataset/body_rig.h"
#include "tstn/network/model/checkpoint.h"
#include "tstn/network/model/checkpoint_info.h"
#include "tstn/network/model/skinning.h"
#include "tstn/network/model/source_rest.h"
#include "tstn/network/model/tensor_convert.h"

namespace tstn::network {
namespace {

using test::TempDir;

geometry::Pose random_pose(int joints, std::uint64_t seed, double spread) {
  std::mt19937_64 g(seed);
  std::normal_distribution<double> n(0.0, spread);
  geometry::Pose pose = geometry::Pose::identity(joints);
  for (auto& q : pose.rotations) {
    const Eigen::Vector3d axis(n(g), n(g), n(g));
    q = Eigen::Quaterniond(Eigen::AngleAxisd(axis.norm(), axis.normalized()));
  }
  return pose;
}

torch::Tensor rotation_tensor(const geometry::Pose& pose) {
  std::vector<torch::Tensor> R;
  for (const auto& q : pose.rotations) {
    const Eigen::Matrix<double, 3, 3, Eigen::RowMajor> m = q.normalized().toRotationMatrix();
    R.push_back(torch::from_blob(const_cast<double*>(m.data()), {3, 3}, torch::kFloat64).clone());
  }
  return torch::stack(R).unsqueeze(0);
}

// A small single-frame skinned generator for `body` and its rig; carry_source with the rig's basis.
NetworkOptions skinned_options(const geometry::BodyModel& body, const SkinningRig& rig, bool carry_source = false) {
  NetworkOptions o;
  o.num_vertices = static_cast<int>(body.num_vertices());
  o.num_joints = rig.num_joints();
  o.window = 1;
  o.width = 16;
  o.temporal = Temporal::kNone;
  o.decoder = DecoderKind::kMlp;
  o.output = OutputKind::kSkinned;
  o.carry_source = carry_source;
  o.shape_components = carry_source ? static_cast<int>(rig.shape_basis.cols()) : 0;
  o.pooled_discriminator = true;
  return o;
}

TEST(BodyRig, SkinningMatchesTheBodyModelsOwnPosing) {
  const auto body = geometry::load_body_model("procedural:800");
  const SkinningRig rig = body_rig(*body);
  const std::vector<std::int64_t> parents(rig.parents.begin(), rig.parents.end());
  const auto W = matrix_to_tensor(rig.weights, torch::kFloat64);
  Eigen::VectorXd beta = Eigen::VectorXd::Zero(body->num_shape_parameters());
  beta(0) = 0.8;
  beta(5) = -0.6;
  const auto rest = body->rest_vertices(beta);
  const auto joints = body->joints(beta);
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const geometry::Pose pose = random_pose(body->skeleton().size(), seed, 0.5);
    const geometry::Vertices expected = body->posed_vertices(beta, pose);
    const auto out = skin_vertices(to_tensor(rest, torch::kFloat64).unsqueeze(0),
                                   to_tensor(geometry::Vertices(joints), torch::kFloat64).unsqueeze(0),
                                   rotation_tensor(pose), W, parents)[0];
    const double error = (out - to_tensor(expected, torch::kFloat64)).abs().max().item<double>();
    EXPECT_LT(error, 1e-5) << "pose " << seed;
  }
}

TEST(BodyRig, TheJointRegressorGivesTheJointsOfShapesItNeverSaw) {
  const auto body = geometry::load_body_model("procedural:800");
  const geometry::JointRegressor regressor = geometry::fit_joint_regressor(*body);
  // The body's joints move by centimetres across its shapes; the regressor must follow them to
  // within a few millimetres on held-out shapes.
  EXPECT_LT(regressor.max_error, 0.005);
  for (Eigen::Index j = 0; j < regressor.R.rows(); ++j) EXPECT_NEAR(regressor.R.row(j).sum(), 1.0, 1e-9);
  // Against a shape drawn here, at the edge of the range.
  Eigen::VectorXd beta = Eigen::VectorXd::Constant(body->num_shape_parameters(), 1.2);
  const Eigen::MatrixXd predicted = regressor.R * body->rest_vertices(beta);
  const geometry::JointPositions truth = body->joints(beta);
  const geometry::JointPositions mean = body->joints(Eigen::VectorXd::Zero(body->num_shape_parameters()));
  EXPECT_LT((predicted - truth).rowwise().norm().maxCoeff(), 0.01);
  EXPECT_GT((truth - mean).rowwise().norm().maxCoeff(), 0.03);  // the shape did move the joints
}

// Review: the rig is stored as float32 buffers; a body's regressor (hundreds of coefficients a
// row) must still pass the loader's checks and come back within float precision.
TEST(BodyRig, ASkinnedModelOfARealRigSavesAndLoads) {
  TempDir dir;
  const auto body = geometry::load_body_model("procedural:800");
  const SkinningRig rig = body_rig(*body);
  NetworkOptions o = skinned_options(*body, rig);
  LoadedModel model;
  model.info.network = o;
  model.generator = Generator(o);
  model.generator->set_rig(rig);
  model.faces = body->faces();
  save_model(model, dir / "m.pt");
  const LoadedModel back = load_model(dir / "m.pt");
  const SkinningRig again = back.generator->rig();
  EXPECT_EQ(again.parents, rig.parents);
  EXPECT_LT((again.joint_regressor - rig.joint_regressor).cwiseAbs().maxCoeff(), 1e-5 * rig.joint_regressor.cwiseAbs().maxCoeff());
  EXPECT_LT((again.weights - rig.weights).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT((again.template_rest - rig.template_rest).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_EQ(again.shape_basis.cols(), 0);  // only a carry_source generator keeps the basis

  // carry_source: the options, the basis and the rigid pairs come back, and so does the output.
  o = skinned_options(*body, rig, /*carry_source=*/true);
  LoadedModel carry;
  carry.info.network = o;
  torch::manual_seed(3);
  carry.generator = Generator(o);
  carry.generator->set_rig(rig);
  carry.faces = body->faces();
  save_model(carry, dir / "c.pt");
  LoadedModel loaded = load_model(dir / "c.pt");
  EXPECT_TRUE(loaded.info.network.carry_source);
  EXPECT_FALSE(loaded.info.network.given_source_rest);
  EXPECT_EQ(loaded.info.network.shape_components, o.shape_components);
  // A model trained on the true rest says so.
  carry.info.network.given_source_rest = true;
  save_model(carry, dir / "g.pt");
  const LoadedModel given = load_model(dir / "g.pt");
  EXPECT_TRUE(given.info.network.given_source_rest);
  // Under schema 3, which a tstn without the flag refuses; every other model stays schema 2.
  EXPECT_EQ(given.info.schema, kGivenRestSchema);
  EXPECT_EQ(loaded.info.schema, kPlainCheckpointSchema);
  EXPECT_LT((loaded.generator->rig().shape_basis - rig.shape_basis).cwiseAbs().maxCoeff(), 1e-6);
  const auto rest = to_tensor(body->rest_vertices(Eigen::VectorXd::Zero(body->num_shape_parameters())), torch::kFloat32);
  const auto frame = centre_frames(to_tensor(body->posed_vertices(Eigen::VectorXd::Zero(body->num_shape_parameters()),
                                                                  random_pose(body->skeleton().size(), 4, 0.3)),
                                             torch::kFloat32));
  torch::NoGradGuard no_grad;
  carry.generator->eval();
  loaded.generator->eval();
  const auto a = carry.generator->forward(frame.unsqueeze(0).unsqueeze(0), rest.unsqueeze(0));
  const auto b = loaded.generator->forward(frame.unsqueeze(0).unsqueeze(0), rest.unsqueeze(0));
  EXPECT_LT((a - b).abs().max().item<float>(), 1e-6);
}

TEST(BodyRig, TheShapeBasisHoldsShapesItNeverSaw) {
  const auto body = geometry::load_body_model("procedural:800");
  const geometry::ShapeBasis basis = geometry::fit_shape_basis(*body);
  EXPECT_GE(basis.basis.cols(), 4);
  EXPECT_LT(basis.rms_error, 0.001);
  const Eigen::MatrixXd gram = basis.basis.transpose() * basis.basis;
  EXPECT_LT((gram - Eigen::MatrixXd::Identity(gram.rows(), gram.cols())).cwiseAbs().maxCoeff(), 1e-9);
  // A shape drawn here: the basis takes its offset from the mean (less its translation) to within 2 mm.
  const Eigen::VectorXd beta = Eigen::VectorXd::LinSpaced(body->num_shape_parameters(), -1.2, 1.2);
  const geometry::Vertices mean = body->rest_vertices(Eigen::VectorXd::Zero(body->num_shape_parameters()));
  geometry::Vertices offset = body->rest_vertices(beta) - mean;
  offset.rowwise() -= offset.colwise().mean();
  Eigen::VectorXd d(3 * mean.rows());
  for (Eigen::Index v = 0; v < mean.rows(); ++v) d.segment<3>(3 * v) = offset.row(v).transpose();
  const Eigen::VectorXd e = d - basis.basis * (basis.basis.transpose() * d);
  EXPECT_GT(d.cwiseAbs().maxCoeff(), 0.03);
  double worst = 0;
  for (Eigen::Index v = 0; v < mean.rows(); ++v) worst = std::max(worst, e.segment<3>(3 * v).norm());
  EXPECT_LT(worst, 0.002);
}

// carry_source, untrained: the rest it estimates from a posed frame is the body's own rest; a body's
// shape carried onto itself gives the frame back; onto another body it lands near the truth, where
// copying the frame is far off. On the procedural body, whose estimate is biased most, it lands
// nearer still when given the source's true rest (what a given_source_rest model is trained with);
// on MakeHuman an untrained head's rotations, not the 2 mm estimate, dominate its error.
struct CarryBounds {
  double spread;     // radians, the random pose's spread per joint
  double rest_mean;  // metres, the estimated rest's mean vertex error
  double rest_max;   // metres, its largest
  double self;       // metres, the RMSD of the body carried onto itself from its frame
  bool given_is_nearer = false;  // the source's true rest lands nearer the truth than the estimate
};

void check_carry_source(const geometry::BodyModel& body, const Eigen::VectorXd& beta, const Eigen::VectorXd& other,
                        const CarryBounds& bound) {
  const SkinningRig rig = body_rig(body);
  const NetworkOptions o = skinned_options(body, rig, /*carry_source=*/true);
  torch::manual_seed(1);
  Generator g(o);
  g->set_rig(rig);
  g->eval();
  torch::NoGradGuard no_grad;
  const auto truth = to_tensor(body.rest_vertices(beta), torch::kFloat32);
  const auto target = to_tensor(body.rest_vertices(other), torch::kFloat32);
  const auto rig_rest = to_tensor(rig.template_rest, torch::kFloat32);
  const auto centred = [](const torch::Tensor& x) { return x - x.mean(-2, true); };
  const auto rmsd = [](const torch::Tensor& a, const torch::Tensor& b) {
    return (a - b).norm(2, -1).square().mean().sqrt().item<double>();
  };
  for (std::uint64_t seed : {1u, 2u}) {
    const geometry::Pose pose = random_pose(body.skeleton().size(), seed, bound.spread);
    const auto frame = centred(to_tensor(body.posed_vertices(beta, pose), torch::kFloat32)).unsqueeze(0).unsqueeze(0);
    const GeneratorOutput parts = g->forward_parts(frame, truth.unsqueeze(0));
    const auto error = (centred(parts.source_rest[0][0]) - centred(truth)).norm(2, 1);
    // The template is centimetres from the truth: the estimate must be a fraction of that.
    const double from_template = (centred(rig_rest) - centred(truth)).norm(2, 1).mean().item<double>();
    EXPECT_GT(from_template, 4 * bound.rest_mean) << body.name();
    EXPECT_LT(error.mean().item<double>(), bound.rest_mean) << body.name() << ", pose " << seed;
    EXPECT_LT(error.max().item<double>(), bound.rest_max) << body.name() << ", pose " << seed;
    EXPECT_LT(rmsd(parts.vertices, frame), bound.self) << body.name() << ", pose " << seed;
    const auto posed_target = centred(to_tensor(body.posed_vertices(other, pose), torch::kFloat32));
    const double copy = rmsd(frame[0][0], posed_target);
    const double estimated = rmsd(g->forward(frame, target.unsqueeze(0))[0][0], posed_target);
    EXPECT_LT(estimated, copy / 4) << body.name() << ", pose " << seed << ": copying the frame is " << copy << " m off";
    // Uncentred: where the given rest lies does not matter.
    const auto given_rest = (truth + torch::tensor({0.4f, -0.2f, 1.0f})).unsqueeze(0);
    const double given = rmsd(g->forward(frame, target.unsqueeze(0), given_rest)[0][0], posed_target);
    if (bound.given_is_nearer) EXPECT_LT(given, estimated) << body.name() << ", pose " << seed;
    EXPECT_LT(given, copy / 4) << body.name() << ", pose " << seed;
  }
}

TEST(BodyRig, ACarrySourceGeneratorEstimatesAPosedBodysRest) {
  const auto body = geometry::load_body_model("procedural:800");
  Eigen::VectorXd beta = Eigen::VectorXd::Zero(body->num_shape_parameters()), other = beta;
  beta(0) = 1.0;
  beta(2) = -0.8;
  beta(6) = 1.2;
  other(1) = -1.0;
  other(5) = 0.9;
  // The procedural body's weights blend widely, so fewer of its pairs are rigid, and a pose moves
  // them more: 3.5 to 4.9 mm mean (28 mm from the template) and 6.6 to 9.2 mm back onto itself here.
  check_carry_source(*body, beta, other, {0.2, 0.007, 0.035, 0.014, /*given_is_nearer=*/true});
}

// A given_source_rest model's estimate of a whole motion's rest (estimate_source_rest) adds the fit
// through the skinning to the pair fit: on the procedural body's own motions it lands within a
// fraction of a millimetre of the truth, where the pair fit alone is millimetres off. A model
// trained on the pair fit keeps the pair fit.
TEST(BodyRig, TheSkinningFitRecoversAMotionsRestWhereThePairFitIsOff) {
  const auto body = geometry::load_body_model("procedural:1000");
  const SkinningRig rig = body_rig(*body);
  NetworkOptions o = skinned_options(*body, rig, /*carry_source=*/true);
  Generator pairs(o);
  pairs->set_rig(rig);
  o.given_source_rest = true;
  Generator skinning(o);
  skinning->set_rig(rig);
  const auto centred = [](const torch::Tensor& x) { return x - x.mean(-2, true); };
  for (int s = 0; s < 2; ++s) {
    Eigen::VectorXd beta = Eigen::VectorXd::Zero(body->num_shape_parameters());
    beta(s) = 1.0;
    beta(s + 3) = -0.8;
    const auto motion = geometry::load_motion_sequence("random:" + std::to_string(1001 + s),
                                                       [&]() -> const geometry::BodyModel& { return *body; }, beta, {});
    const auto frames = centre_frames(to_tensor(motion, torch::kFloat32));
    const auto truth = centred(to_tensor(body->rest_vertices(beta), torch::kFloat32));
    const auto error = [&](const torch::Tensor& rest) { return (centred(rest) - truth).norm(2, 1); };
    const auto by_pairs = error(pairs->estimate_source_rest(frames)), by_skinning = error(skinning->estimate_source_rest(frames));
    EXPECT_GT(by_pairs.mean().item<double>(), 0.003) << "motion " << s;
    EXPECT_LT(by_skinning.mean().item<double>(), 0.0005) << "motion " << s;
    EXPECT_LT(by_skinning.max().item<double>(), 0.002) << "motion " << s;
  }
  // The skinning fit refuses a rig that does not fit the frames.
  SkinningModel wrong{torch::ones({10, 3}), torch::ones({3, 10}), {-1, 0, 1}};
  const auto rest = to_tensor(rig.template_rest, torch::kFloat32);
  test::expect_error<InvalidInput>(
      [&] { refine_rest_by_skinning(rest.unsqueeze(0), rest, rest, matrix_to_tensor(rig.shape_basis), wrong); },
      {"weights [" + std::to_string(rest.size(0)) + ", J]"});
}

TEST(BodyRig, ACarrySourceGeneratorEstimatesAPosedMakeHumansRest) {
  TSTN_REQUIRE_SHARED_DATA(data);
  const auto body = geometry::load_body_model("makehuman:" + (data / "makehuman").string(), 2000);
  // Shapes of the datasets' range (an adult of either sex, lean to heavy).
  Eigen::VectorXd beta(9), other(9);
  beta << 0.45, 0.2, -0.3, 0.35, 0.25, -0.2, 0.3, -0.3, 0.0;
  other << -0.45, -0.1, 0.3, -0.3, -0.25, 0.2, -0.3, 0.0, 0.3;
  // 2.2 to 2.4 mm mean, 4.8 at most, 2.5 to 3.0 mm back onto itself here.
  check_carry_source(*body, beta, other, {0.35, 0.0035, 0.008, 0.005});
}

}  // namespace
}  // namespace tstn::network
