#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "tstn/geometry/bodies/linear_blend_skinning.h"
#include "tstn/geometry/bodies/load_body_model.h"
#include "tstn/geometry/bodies/procedural_body.h"
#include "tstn/geometry/mesh/bounding_box.h"
#include "tstn/geometry/mesh/topology_report.h"
#include "test_support.h"

namespace tstn::geometry {
namespace {

// One template shared by the tests of this file: building it is the slow part.
const ProceduralBody& body() {
  static const ProceduralBody b;
  return b;
}

Eigen::VectorXd only(int parameter, double value) {
  Eigen::VectorXd beta = Eigen::VectorXd::Zero(ProceduralBody::kNumParameters);
  beta(parameter) = value;
  return beta;
}

TEST(ProceduralBody, TemplateIsAWatertightSphereOfTheRequestedSize) {
  const Mesh m = body().rest_mesh(Eigen::VectorXd());
  const TopologyReport r = topology_report(m.F, m.num_vertices());
  EXPECT_TRUE(r.is_watertight());
  EXPECT_EQ(r.components, 1);
  EXPECT_EQ(r.euler_characteristic, 2);
  EXPECT_NEAR(static_cast<double>(m.num_vertices()), 2000.0, 100.0);
  const BoundingBox box = bounding_box(m.V);
  EXPECT_NEAR(box.extent().y(), 1.75, 0.05);   // an adult's height, metres
  EXPECT_NEAR(box.min.y(), 0.0, 0.01);         // standing on the ground
  EXPECT_NEAR(box.center().x(), 0.0, 0.02);    // left-right symmetric
}

TEST(ProceduralBody, SkeletonAndParameters) {
  EXPECT_EQ(body().skeleton().size(), 21);
  EXPECT_NO_THROW(body().skeleton().validate("test"));
  EXPECT_GE(body().num_shape_parameters(), 8);
  EXPECT_EQ(body().skeleton().find("l_elbow"), 7);
  EXPECT_THROW(body().rest_vertices(Eigen::VectorXd::Zero(11)), InvalidInput);
}

TEST(ProceduralBody, ConstructionIsDeterministic) {
  ProceduralBodyOptions options;
  options.target_vertices = 800;
  const ProceduralBody a(options), b(options);
  EXPECT_EQ(a.faces(), b.faces());
  EXPECT_EQ(a.rest_vertices(Eigen::VectorXd()), b.rest_vertices(Eigen::VectorXd()));
  EXPECT_EQ(a.part_labels(), b.part_labels());
  EXPECT_NEAR(static_cast<double>(a.num_vertices()), 800.0, 60.0);
  EXPECT_TRUE(topology_report(a.faces(), a.num_vertices()).is_watertight());
}

TEST(ProceduralBody, ResolutionIsChecked) {
  ProceduralBodyOptions options;
  options.target_vertices = 100;
  EXPECT_THROW(ProceduralBody{options}, InvalidInput);
  EXPECT_THROW(load_body_model("procedural:lots"), InvalidInput);
  EXPECT_THROW(load_body_model("cartoon"), InvalidInput);
}

TEST(ProceduralBody, SkinWeightsArePartitionsOfUnity) {
  const SkinWeights& W = body().skin_weights();
  ASSERT_EQ(W.rows(), body().num_vertices());
  ASSERT_EQ(W.cols(), 21);
  for (Eigen::Index v = 0; v < W.rows(); ++v) {
    int count = 0;
    double sum = 0;
    for (SkinWeights::InnerIterator it(W, v); it; ++it) {
      EXPECT_GT(it.value(), 0.0);
      sum += it.value();
      ++count;
    }
    EXPECT_LE(count, 4);
    EXPECT_NEAR(sum, 1.0, 1e-12);
  }
}

TEST(ProceduralBody, PartLabelsFollowTheAnatomy) {
  const Vertices V = body().rest_vertices(Eigen::VectorXd());
  const auto& labels = body().part_labels();
  const auto& s = body().skeleton();
  Eigen::Index top, left, right;
  V.col(1).maxCoeff(&top);
  V.col(0).maxCoeff(&left);
  V.col(0).minCoeff(&right);
  EXPECT_EQ(labels[static_cast<std::size_t>(top)], s.find("head"));
  EXPECT_EQ(labels[static_cast<std::size_t>(left)], s.find("l_wrist"));
  EXPECT_EQ(labels[static_cast<std::size_t>(right)], s.find("r_wrist"));
  Eigen::Index front_foot;
  (V.col(2).array() - 10.0 * V.col(1).array()).maxCoeff(&front_foot);  // low and forward
  const std::string toe = s.names[static_cast<std::size_t>(labels[static_cast<std::size_t>(front_foot)])];
  EXPECT_TRUE(toe == "l_toe" || toe == "r_toe" || toe == "l_ankle" || toe == "r_ankle") << toe;
}

TEST(ProceduralBody, MeanShapeIsTheTemplate) {
  const Vertices V = body().rest_vertices(Eigen::VectorXd());
  const Vertices V0 = body().rest_vertices(Eigen::VectorXd::Zero(10));
  EXPECT_EQ(V, V0);
  EXPECT_EQ(body().joints(Eigen::VectorXd()).rows(), 21);
}

TEST(ProceduralBody, EveryParameterChangesTheShapeAndKeepsTheFeetDown) {
  const Vertices V0 = body().rest_vertices(Eigen::VectorXd());
  for (int p = 0; p < ProceduralBody::kNumParameters; ++p) {
    SCOPED_TRACE(body().shape_parameter_names()[static_cast<std::size_t>(p)]);
    const Vertices V = body().rest_vertices(only(p, 1.5));
    EXPECT_GT((V - V0).rowwise().norm().maxCoeff(), 0.01);
    EXPECT_NEAR(V.col(1).minCoeff(), V0.col(1).minCoeff(), 1e-12);
  }
}

TEST(ProceduralBody, ParametersMeanWhatTheySay) {
  const Vertices V0 = body().rest_vertices(Eigen::VectorXd());
  const BoundingBox b0 = bounding_box(V0);
  EXPECT_GT(bounding_box(body().rest_vertices(only(ProceduralBody::kHeight, 1))).extent().y(),
            b0.extent().y() * 1.04);
  EXPECT_GT(bounding_box(body().rest_vertices(only(ProceduralBody::kArmLength, 1))).extent().x(),
            b0.extent().x() + 0.05);
  const auto& s = body().skeleton();
  const JointPositions P0 = body().joints(Eigen::VectorXd());
  const JointPositions PL = body().joints(only(ProceduralBody::kLegLength, 1));
  EXPECT_GT(PL(s.find("pelvis"), 1), P0(s.find("pelvis"), 1) + 0.05);  // longer legs lift the hips
  const JointPositions PS = body().joints(only(ProceduralBody::kShoulderWidth, 1));
  EXPECT_GT(PS(s.find("l_shoulder"), 0), P0(s.find("l_shoulder"), 0) + 0.02);
  // Belly: the waist's front comes forward.
  auto front_at_waist = [](const Vertices& V) {
    double z = -1;
    for (Eigen::Index v = 0; v < V.rows(); ++v) {
      if (std::abs(V(v, 1) - 1.06) < 0.05 && std::abs(V(v, 0)) < 0.05) z = std::max(z, V(v, 2));
    }
    return z;
  };
  EXPECT_GT(front_at_waist(body().rest_vertices(only(ProceduralBody::kBelly, 1.5))),
            front_at_waist(V0) + 0.03);
  // Girth widens the trunk.
  auto waist_width = [](const Vertices& V) {
    double w = 0;
    for (Eigen::Index v = 0; v < V.rows(); ++v) {
      if (std::abs(V(v, 1) - 1.10) < 0.03) w = std::max(w, std::abs(V(v, 0)));
    }
    return w;
  };
  EXPECT_GT(waist_width(body().rest_vertices(only(ProceduralBody::kGirth, 1.5))), waist_width(V0) * 1.1);
}

TEST(LinearBlendSkinning, IdentityPoseGivesTheRestShape) {
  for (double h : {0.0, 1.0, -1.5}) {
    const Eigen::VectorXd beta = only(ProceduralBody::kGirth, h);
    const Vertices rest = body().rest_vertices(beta);
    const Vertices posed = body().posed_vertices(beta, Pose::identity(21));
    EXPECT_LT((posed - rest).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(LinearBlendSkinning, RootMotionIsRigid) {
  const Eigen::VectorXd beta = only(ProceduralBody::kHeight, 0.5);
  const Vertices rest = body().rest_vertices(beta);
  const JointPositions P = body().joints(beta);
  Pose pose = Pose::identity(21);
  const Eigen::Quaterniond R(Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.2, 1.0, -0.3).normalized()));
  pose.rotations[0] = R;
  pose.translation = Eigen::Vector3d(0.3, -0.1, 2.0);
  const Vertices posed = body().posed_vertices(beta, pose);
  const Eigen::Vector3d root = P.row(0).transpose();
  for (Eigen::Index v = 0; v < rest.rows(); ++v) {
    const Eigen::Vector3d expected = R * (rest.row(v).transpose() - root) + root + pose.translation;
    EXPECT_LT((posed.row(v).transpose() - expected).norm(), 1e-12);
  }
}

TEST(LinearBlendSkinning, BendingAnElbowMovesOnlyTheForearmSide) {
  const Vertices rest = body().rest_vertices(Eigen::VectorXd());
  const JointPositions P = body().joints(Eigen::VectorXd());
  const int elbow = body().skeleton().find("l_elbow");
  Pose pose = Pose::identity(21);
  pose.rotations[static_cast<std::size_t>(elbow)] =
      Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()));
  const Vertices posed = body().posed_vertices(Eigen::VectorXd(), pose);
  const JointPositions PJ = posed_joints(body().skeleton(), P, pose);
  EXPECT_LT((PJ.row(elbow) - P.row(elbow)).norm(), 1e-12);
  const int wrist = body().skeleton().find("l_wrist");
  // The wrist swings a quarter turn about the elbow, from +X to -Z.
  const Eigen::Vector3d d = (PJ.row(wrist) - PJ.row(elbow)).transpose();
  const Eigen::Vector3d d0 = (P.row(wrist) - P.row(elbow)).transpose();
  EXPECT_LT((d - pose.rotations[static_cast<std::size_t>(elbow)] * d0).norm(), 1e-12);
  EXPECT_LT(d.z(), -0.2);
  for (Eigen::Index v = 0; v < rest.rows(); ++v) {
    if (rest(v, 0) < 0.3) {  // trunk, right side
      EXPECT_LT((posed.row(v) - rest.row(v)).norm(), 1e-9) << v;
    }
  }
  EXPECT_THROW(linear_blend_skinning(rest, body().skeleton(), P, body().skin_weights(), Pose::identity(5)),
               InvalidInput);
}

TEST(BodyModel, ParseBeta) {
  EXPECT_EQ(parse_beta("1, -0.5,2e-1"), (Eigen::VectorXd(3) << 1, -0.5, 0.2).finished());
  EXPECT_THROW(parse_beta("1,,2"), InvalidInput);
  EXPECT_THROW(parse_beta("1,x"), InvalidInput);
}

}  // namespace
}  // namespace tstn::geometry
