#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "tstn/evaluation/metrics/contact_score.h"
#include "tstn/evaluation/metrics/edge_error.h"
#include "tstn/evaluation/metrics/velocity.h"
#include "tstn/geometry/core/error.h"
#include "tstn/geometry/io/mesh_io.h"
#include "tstn/geometry/mesh/primitives.h"
#include "planted_hand.h"
#include "test_support.h"

namespace tstn::eval {
namespace {
using test::expect_error;

geometry::MeshSequence two_frames(const geometry::Vertices& a, const geometry::Vertices& b) {
  geometry::MeshSequence s;
  s.frames = {a, b};
  return s;
}

TEST(Velocity, HandBuiltTwoFrameCase) {
  geometry::Vertices start(3, 3);
  start << 0, 0, 0, 1, 0, 0, 0, 1, 0;
  geometry::Vertices truth_end = start, pred_end = start;
  truth_end.row(0) += Eigen::RowVector3d(0.1, 0, 0);   // moves along x
  pred_end.row(0) += Eigen::RowVector3d(0, 0.1, 0);    // predicted along y: 90 degrees, error 0.1 sqrt 2
  truth_end.row(1) += Eigen::RowVector3d(0, 0, 0.2);   // both move the same way, twice as far predicted
  pred_end.row(1) += Eigen::RowVector3d(0, 0, 0.4);
  // vertex 2 stands still in the truth and moves 0.05 in the prediction: counted in L2, skipped in direction
  pred_end.row(2) += Eigen::RowVector3d(0.05, 0, 0);
  const VelocityError v = velocity_error(two_frames(start, truth_end), two_frames(start, pred_end));
  EXPECT_NEAR(v.l2, (0.1 * std::sqrt(2.0) + 0.2 + 0.05) / 3.0, 1e-12);
  EXPECT_NEAR(v.direction_degrees, (90.0 + 0.0) / 2.0, 1e-9);
  EXPECT_EQ(v.terms, 3);
  EXPECT_EQ(v.counted, 2);
  EXPECT_EQ(v.skipped, 1);
  const VelocityError same = velocity_error(two_frames(start, truth_end), two_frames(start, truth_end));
  EXPECT_EQ(same.l2, 0.0);
  EXPECT_NEAR(same.direction_degrees, 0.0, 1e-12);
  expect_error<InvalidInput>([&] { velocity_error(two_frames(start, truth_end), geometry::MeshSequence{}); },
                             {"at least 2 frames"});
}

TEST(EdgeError, ZeroUnderRigidMotionAndTheScaleUnderScaling) {
  const geometry::Mesh m = geometry::make_icosphere(2);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(1.1, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const geometry::Vertices moved = (m.V * R.transpose()).rowwise() + Eigen::RowVector3d(3, -1, 2);
  EXPECT_LT(edge_error(m, moved).mean, 1e-12);
  const EdgeError scaled = edge_error(m, geometry::Vertices(1.1 * m.V));
  EXPECT_NEAR(scaled.mean, 0.1, 1e-12);
  EXPECT_NEAR(scaled.max, 0.1, 1e-12);
  geometry::Mesh degenerate = m;
  degenerate.V.row(degenerate.F(0, 1)) = degenerate.V.row(degenerate.F(0, 0));
  EXPECT_EQ(edge_error(degenerate, degenerate.V).skipped_edges, 1);
  EXPECT_EQ(edge_error(degenerate, degenerate.V).mean, 0.0);
  geometry::MeshSequence seq = two_frames(m.V, moved);
  seq.frames.push_back(m.V.topRows(4));
  const std::string message = expect_error<InvalidInput>([&] { edge_error(m, seq); }, {"4 vertices"});
  EXPECT_NE(message.find("frame 2"), std::string::npos) << message;
}

const geometry::ProceduralBody& body() {
  static const geometry::ProceduralBody b(geometry::ProceduralBodyOptions{800});
  return b;
}

TEST(ContactScore, OneOnIdenticalSequencesAndDropsWhenTheHandMovesAway) {
  const test::PlantedHand planted = test::plant_hand(body(), Eigen::VectorXd());
  ASSERT_FALSE(planted.hand_contacts.empty());
  // Two frames a little further in, so that the hand touches in both.
  const geometry::Vertices a = body().posed_vertices(Eigen::VectorXd(), test::shoulder_down(body(), planted.degrees + 1));
  const geometry::Vertices b = body().posed_vertices(Eigen::VectorXd(), test::shoulder_down(body(), planted.degrees + 2));
  const geometry::BodyParts parts = test::body_parts(body());
  const auto truth = two_frames(a, b);
  const ContactScore same = contact_score(truth, truth, parts);
  EXPECT_GT(same.truth_contacts, 0);
  EXPECT_EQ(same.precision, 1.0);
  EXPECT_EQ(same.recall, 1.0);
  EXPECT_EQ(same.f1, 1.0);
  // The prediction lifts the arm 15 degrees away from the body: the hand's contacts are lost.
  const geometry::Vertices lifted = body().posed_vertices(Eigen::VectorXd(), test::shoulder_down(body(), planted.degrees - 15));
  const ContactScore away = contact_score(truth, two_frames(lifted, lifted), parts);
  EXPECT_LT(away.recall, 1.0);
  EXPECT_LT(away.f1, 1.0);
  EXPECT_EQ(away.truth_contacts, same.truth_contacts);
  // Pushed 10 degrees further in, the hand sinks into the body: penetrations appear.
  const geometry::Vertices sunk = body().posed_vertices(Eigen::VectorXd(), test::shoulder_down(body(), planted.degrees + 10));
  const ContactScore deep = contact_score(truth, two_frames(sunk, sunk), parts);
  EXPECT_GT(deep.penetrating_per_frame, same.penetrating_per_frame);
  EXPECT_GT(deep.max_depth, 0.0);
  EXPECT_LE(deep.max_depth, ContactOptions{}.max_depth);
}

}  // namespace
}  // namespace tstn::eval
