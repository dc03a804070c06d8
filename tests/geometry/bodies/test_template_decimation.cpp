#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "tstn/geometry/bodies/load_body_model.h"
#include "tstn/geometry/bodies/procedural_body.h"
#include "tstn/geometry/bodies/template_decimation.h"
#include "tstn/geometry/mesh/topology_report.h"
#include "test_support.h"

namespace tstn::geometry {
namespace {

std::shared_ptr<const ProceduralBody> full() {
  static const auto b = std::make_shared<const ProceduralBody>(ProceduralBodyOptions{1500});
  return b;
}

const DecimatedBody& small() {
  static const DecimatedBody b(full(), 500);
  return b;
}

TEST(TemplateDecimation, ResultIsAClosedMeshOfTheTargetSize) {
  EXPECT_LE(small().num_vertices(), 500);
  EXPECT_GE(small().num_vertices(), 480);
  const TopologyReport r = topology_report(small().faces(), small().num_vertices());
  EXPECT_TRUE(r.is_watertight());
  EXPECT_EQ(r.euler_characteristic, 2);
}

TEST(TemplateDecimation, CorrespondenceIsBarycentricOnTheOriginalSurface) {
  const DecimationMap& map = small().map();
  EXPECT_EQ(map.source_vertices, full()->num_vertices());
  for (Eigen::Index i = 0; i < map.num_vertices(); ++i) {
    EXPECT_NEAR(map.weights.row(i).sum(), 1.0, 1e-12);
    EXPECT_GE(map.weights.row(i).minCoeff(), 0.0);
    // The three corners are one face of the original template.
    bool found = false;
    for (Eigen::Index f = 0; f < full()->faces().rows() && !found; ++f) {
      found = full()->faces().row(f) == map.corners.row(i);
    }
    EXPECT_TRUE(found) << i;
    if (i > 40) break;  // a sample is enough for the face search
  }
}

TEST(TemplateDecimation, MappingIsExactOnTheRestPose) {
  // The decimated rest mesh is, by construction, the mapped full rest mesh: applying the map to the
  // full template gives it exactly, and each mapped vertex lies on its source triangle.
  const Vertices full_rest = full()->rest_vertices(Eigen::VectorXd());
  const Vertices mapped = small().map().apply(full_rest);
  EXPECT_EQ(mapped, small().rest_vertices(Eigen::VectorXd()));
  const auto& m = small().map();
  for (Eigen::Index i = 0; i < m.num_vertices(); ++i) {
    const Eigen::Vector3d a = full_rest.row(m.corners(i, 0)).transpose();
    const Eigen::Vector3d b = full_rest.row(m.corners(i, 1)).transpose();
    const Eigen::Vector3d c = full_rest.row(m.corners(i, 2)).transpose();
    const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
    EXPECT_LT(std::abs(n.dot(mapped.row(i).transpose() - a)), 1e-12);  // in the triangle's plane
  }
}

TEST(TemplateDecimation, ShapesAndPosesCarryOver) {
  Eigen::VectorXd beta = Eigen::VectorXd::Zero(10);
  beta(ProceduralBody::kGirth) = 1.5;
  const Vertices rest = small().rest_vertices(beta);
  EXPECT_LT((small().posed_vertices(beta, Pose::identity(21)) - rest).cwiseAbs().maxCoeff(), 1e-12);
  Pose pose = Pose::identity(21);
  pose.rotations[0] = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitY());
  pose.translation = Eigen::Vector3d(0.1, 0.2, 0.3);
  const Vertices posed = small().posed_vertices(beta, pose);
  const Eigen::Vector3d root = small().joints(beta).row(0).transpose();
  for (Eigen::Index v = 0; v < rest.rows(); ++v) {
    const Eigen::Vector3d expected = pose.rotations[0] * (rest.row(v).transpose() - root) + root + pose.translation;
    EXPECT_LT((posed.row(v).transpose() - expected).norm(), 1e-12);
  }
  for (Eigen::Index v = 0; v < small().skin_weights().rows(); ++v) {
    EXPECT_NEAR(small().skin_weights().row(v).sum(), 1.0, 1e-12);
  }
}

TEST(TemplateDecimation, BadTargetsAndInputsAreRefused) {
  EXPECT_THROW(decimate_template(full()->rest_mesh(Eigen::VectorXd()), 50), InvalidInput);
  EXPECT_THROW(decimate_template(full()->rest_mesh(Eigen::VectorXd()), 100000), InvalidInput);
  EXPECT_THROW(small().map().apply(Vertices::Zero(10, 3)), InvalidInput);
}

TEST(TemplateDecimation, MakeHumanToAbout2000Vertices) {
  TSTN_REQUIRE_SHARED_DATA(data);
  const auto body = load_body_model("makehuman:" + (data / "makehuman").string(), 2000);
  EXPECT_LE(body->num_vertices(), 2000);
  EXPECT_GE(body->num_vertices(), 1950);
  EXPECT_TRUE(topology_report(body->faces(), body->num_vertices()).is_watertight());
  EXPECT_EQ(body->skeleton().size(), 31);
  const Vertices male = body->rest_vertices((Eigen::VectorXd(1) << 0.5).finished());
  EXPECT_EQ(male.rows(), body->num_vertices());
}

}  // namespace
}  // namespace tstn::geometry
