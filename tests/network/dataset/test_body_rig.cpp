// The rig a skinned generator takes from its body model: libtorch's skinning with it gives the body
// model's own posing, and its joint regressor gives the body's joints from a rest mesh alone.
#include <gtest/gtest.h>

#include "test_support.h"

#include <random>

#include <torch/torch.h>

#include "tstn/geometry/bodies/joint_regressor.h"
#include "tstn/geometry/bodies/load_body_model.h"
#include "tstn/network/dataset/body_rig.h"
#include "tstn/network/model/checkpoint.h"
#include "tstn/network/model/skinning.h"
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
  NetworkOptions o;
  o.num_vertices = static_cast<int>(body->num_vertices());
  o.num_joints = rig.num_joints();
  o.window = 1;
  o.width = 16;
  o.temporal = Temporal::kNone;
  o.decoder = DecoderKind::kMlp;
  o.output = OutputKind::kSkinned;
  o.pooled_discriminator = true;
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
}

}  // namespace
}  // namespace tstn::network
