#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "tstn/geometry/baselines/contact_preserving_transfer.h"
#include "tstn/geometry/baselines/deformation_transfer.h"
#include "tstn/geometry/bodies/contacts.h"
#include "tstn/geometry/bodies/procedural_body.h"
#include "tstn/geometry/core/error.h"
#include "planted_hand.h"
#include "test_support.h"

namespace tstn::geometry {
namespace {
using test::expect_error;

const ProceduralBody& body() {
  static const ProceduralBody b(ProceduralBodyOptions{800});
  return b;
}

Pose bent_pose() {
  const Skeleton& s = body().skeleton();
  Pose pose = Pose::identity(s.size());
  auto rotate = [&](const char* joint, double degrees, const Eigen::Vector3d& axis) {
    pose.rotations[static_cast<std::size_t>(s.find(joint))] =
        Eigen::Quaterniond(Eigen::AngleAxisd(degrees * M_PI / 180.0, axis.normalized()));
  };
  rotate("l_elbow", 60, Eigen::Vector3d::UnitX());
  rotate("r_shoulder", 40, Eigen::Vector3d::UnitZ());
  rotate("l_knee", 50, Eigen::Vector3d::UnitX());
  rotate("spine", 20, Eigen::Vector3d(1, 1, 0));
  pose.translation = Eigen::Vector3d(0.3, 0.1, -0.2);
  return pose;
}

Eigen::VectorXd shape(double girth, double height) {
  Eigen::VectorXd beta = Eigen::VectorXd::Zero(ProceduralBody::kNumParameters);
  beta(ProceduralBody::kGirth) = girth;
  beta(ProceduralBody::kHeight) = height;
  return beta;
}

TEST(TransferMethod, OntoItsOwnRestMeshReproducesTheSourcePoses) {
  const Eigen::VectorXd beta = shape(0.5, -0.3);
  const Mesh rest = body().rest_mesh(beta);
  const DeformationTransferSolver solver(rest, rest.V);
  EXPECT_EQ(solver.num_unknowns(), rest.num_vertices() + rest.num_faces() - 1);
  for (const Pose& pose : {bent_pose(), Pose::identity(body().skeleton().size())}) {
    const Vertices posed = body().posed_vertices(beta, pose);
    const Vertices out = solver.transfer(posed);
    EXPECT_LT((out - posed).rowwise().norm().maxCoeff(), 1e-6);
  }
}

TEST(TransferMethod, CommutesWithARigidMotionOfTheSource) {
  const Mesh source = body().rest_mesh(shape(0.0, 0.0));
  const Vertices target = body().rest_vertices(shape(1.5, 1.0));
  const DeformationTransferSolver solver(source, target);
  const Vertices posed = body().posed_vertices(shape(0.0, 0.0), bent_pose());
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.3, 1, -0.2).normalized()).toRotationMatrix();
  const Eigen::RowVector3d t(1.0, -2.0, 0.5);
  const Vertices moved = (posed * R.transpose()).rowwise() + t;
  const Vertices a = solver.transfer(posed), b = solver.transfer(moved);
  // Rotating the source rotates the output, up to one translation of the whole result.
  const Vertices rotated = a * R.transpose();
  const Eigen::RowVector3d offset = (b - rotated).colwise().mean();
  EXPECT_LT(((b - rotated).rowwise() - offset).rowwise().norm().maxCoeff(), 1e-8);
  // And the result has the target's build, not the source's: its rest pose is the target.
  EXPECT_LT((solver.transfer(source.V) - target).rowwise().norm().maxCoeff(), 1e-8);
}

TEST(TransferMethod, RefusesMismatchedAndDegenerateInput) {
  const Mesh rest = body().rest_mesh(Eigen::VectorXd());
  expect_error<InvalidInput>([&] { DeformationTransferSolver(rest, rest.V.topRows(10)); },
                             {"10 vertices", std::to_string(rest.num_vertices())});
  Mesh flat = rest;
  flat.V.row(flat.F(5, 1)) = flat.V.row(flat.F(5, 0));
  expect_error<InvalidInput>([&] { DeformationTransferSolver(flat, rest.V); }, {"triangle", "zero area"});
  const DeformationTransferSolver solver(rest, rest.V);
  expect_error<InvalidInput>([&] { solver.transfer(rest.V.topRows(5)); }, {"5 vertices"});
  Mesh split = rest;
  split.V.conservativeResize(rest.num_vertices() + 1, 3);
  split.V.bottomRows(1).setZero();
  expect_error<InvalidInput>([&] { DeformationTransferSolver(split, split.V); }, {"not connected"});
}

BodyParts parts() { return test::body_parts(body()); }

TEST(Contacts, FindsEveryPairOfPartsThatCanTouchAndNoOther) {
  const BodyParts p = parts();
  const int l_wrist = body().skeleton().find("l_wrist"), l_elbow = body().skeleton().find("l_elbow");
  EXPECT_FALSE(p.can_touch(l_wrist, l_wrist));
  EXPECT_FALSE(p.can_touch(l_wrist, l_elbow));  // skeleton neighbours
  EXPECT_TRUE(p.can_touch(l_wrist, body().skeleton().find("l_knee")));
  // The hand against the thigh: the oracle is every pair of vertices, checked by brute force.
  const Vertices V = body().posed_vertices(shape(0.0, 0.0), test::plant_hand(body(), shape(0.0, 0.0)).pose);
  const double epsilon = 0.02;
  std::vector<std::pair<Eigen::Index, Eigen::Index>> expected, found;
  for (Eigen::Index a = 0; a < V.rows(); ++a) {
    for (Eigen::Index b = a + 1; b < V.rows(); ++b) {
      if ((V.row(a) - V.row(b)).norm() <= epsilon &&
          p.can_touch(p.labels()[static_cast<std::size_t>(a)], p.labels()[static_cast<std::size_t>(b)])) {
        expected.emplace_back(a, b);
      }
    }
  }
  for (const Contact& c : find_contacts(V, p, epsilon)) found.emplace_back(c.a, c.b);
  ASSERT_FALSE(expected.empty()) << "the planted hand touches nothing";
  EXPECT_EQ(found, expected);  // the same pairs, sorted
}

double worst_gap(const Vertices& V, const std::vector<Contact>& contacts) {
  double worst = 0.0;
  for (const Contact& c : contacts) worst = std::max(worst, (V.row(c.a) - V.row(c.b)).norm());
  return worst;
}

TEST(ContactPreservingTransfer, KeepsAPlantedContactThatDeformationTransferLoses) {
  const Eigen::VectorXd thin = shape(0.0, 0.0);
  const test::PlantedHand planted = test::plant_hand(body(), thin);
  ASSERT_FALSE(planted.hand_contacts.empty()) << "no shoulder angle brought the hand to the thigh";
  Eigen::VectorXd slim = shape(-1.5, 0.0);
  slim(ProceduralBody::kHipWidth) = -1.5;
  const Mesh source = body().rest_mesh(thin);
  const Vertices target = body().rest_vertices(slim);
  const Vertices pose = body().posed_vertices(thin, planted.pose);
  const ContactPreservingTransfer cpst(source, target, parts());
  const Vertices dt = cpst.deformation_transfer().transfer(pose);
  const ContactPreservingFrame frame = cpst.transfer(pose);
  const double dt_gap = worst_gap(dt, planted.hand_contacts), cpst_gap = worst_gap(frame.V, planted.hand_contacts);
  std::cout << "hand contacts " << planted.hand_contacts.size() << ", imposed " << frame.contacts
            << ", gap dt " << dt_gap << " m, cpst " << cpst_gap << " m, penetrations " << frame.penetrations_before
            << " -> " << frame.penetrations_after << ", rounds " << frame.rounds
            << "\n";
  const double source_gap = worst_gap(pose, planted.hand_contacts);
  EXPECT_GT(dt_gap, 0.02);                      // the slimmer target's hand floats off its hip
  EXPECT_NEAR(cpst_gap, source_gap, 0.001);     // kept at the source's distance
  EXPECT_LT(cpst_gap, 0.01);
  EXPECT_GE(frame.contacts, static_cast<int>(planted.hand_contacts.size()));
  // Away from the contact the result stays deformation transfer's.
  EXPECT_LT((frame.V - dt).rowwise().norm().mean(), 0.01);
}

TEST(ContactPreservingTransfer, PushesPenetratingVerticesOut) {
  const Eigen::VectorXd thin = shape(-1.0, 0.0);
  test::PlantedHand planted = test::plant_hand(body(), thin);
  ASSERT_FALSE(planted.hand_contacts.empty());
  // Turn the arm further in, then transfer to a heavier body: the hand sinks into the thigh.
  const Skeleton& s = body().skeleton();
  auto& q = planted.pose.rotations[static_cast<std::size_t>(s.find("l_shoulder"))];
  q = Eigen::Quaterniond(Eigen::AngleAxisd(4 * M_PI / 180.0, -Eigen::Vector3d::UnitZ())) * q;
  Eigen::VectorXd heavy = shape(1.5, 0.0);
  heavy(ProceduralBody::kHipWidth) = 1.5;
  const ContactPreservingTransfer cpst(body().rest_mesh(thin), body().rest_vertices(heavy), parts());
  const ContactPreservingFrame frame = cpst.transfer(body().posed_vertices(thin, planted.pose));
  EXPECT_GT(frame.penetrations_before, 0);
  EXPECT_LT(frame.penetrations_after, frame.penetrations_before / 4 + 1);
}

}  // namespace
}  // namespace tstn::geometry
