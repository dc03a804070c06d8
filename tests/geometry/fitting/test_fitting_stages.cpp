// Each stage of fit_template alone, on scans of known answer in the template's own topology:
// initial_alignment recovers a similarity, search_limbs swings a limb the scan holds elsewhere, and
// fit_body_model, started at the true placement, recovers shape and pose.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "fitting_body.h"
#include "tstn/geometry/bodies/procedural_body.h"
#include "tstn/geometry/fitting/body_model_fit.h"
#include "tstn/geometry/fitting/initial_alignment.h"
#include "tstn/geometry/fitting/limb_search.h"
#include "tstn/geometry/fitting/surface_search.h"
#include "tstn/geometry/motion/procedural_clips.h"

namespace tstn::geometry {
namespace {

const ProceduralBody& body() { return test::fitting_body(); }

double rmsd(const Vertices& a, const Vertices& b) { return std::sqrt((a - b).rowwise().squaredNorm().mean()); }

int joint(const std::string& name) {
  const auto& names = body().skeleton().names;
  const auto it = std::find(names.begin(), names.end(), name);
  EXPECT_NE(it, names.end()) << name;
  return static_cast<int>(it - names.begin());
}

TEST(InitialAlignment, RecoversAKnownSimilarityOfTheTemplate) {
  const Eigen::VectorXd beta = Eigen::VectorXd::Zero(body().num_shape_parameters());
  const Vertices rest = body().rest_vertices(beta);
  // Scaled, lying Z up (as a scanner in millimetres turned into metres might leave it), turned and moved.
  Similarity truth;
  truth.scale = 1.2;
  truth.rotation = (Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()))
                       .toRotationMatrix();
  truth.translation = Eigen::Vector3d(0.3, -0.2, 1.0);
  const Vertices placed = truth.apply(rest);
  const Scan scan = make_scan(Mesh{placed, body().faces()});
  const InitialAlignment any_up = initial_alignment(rest, scan);
  EXPECT_EQ(any_up.candidates, 24);
  // A body's front and back are alike at this scale: one of the two kept is the answer.
  const double best = rmsd(any_up.best.transform.apply(rest), placed);
  const double other = rmsd(any_up.other_facing.transform.apply(rest), placed);
  const AlignmentCandidate& right = best <= other ? any_up.best : any_up.other_facing;
  EXPECT_LT(std::min(best, other), 0.02) << best << " " << other;  // 1.1 cm when written, on a 2 m body
  EXPECT_NEAR(right.transform.scale, 1.2, 0.03);
  EXPECT_GT(std::max(best, other), 0.05);  // and the other faces the other way
  // Given the up direction, only turns about it are tried.
  InitialAlignmentOptions o;
  o.up = truth.rotation * Eigen::Vector3d::UnitY();
  const InitialAlignment given = initial_alignment(rest, scan, o);
  EXPECT_EQ(given.candidates, 8);
  EXPECT_LT(std::min(rmsd(given.best.transform.apply(rest), placed), rmsd(given.other_facing.transform.apply(rest), placed)),
            0.02);
}

TEST(LimbSearch, SwingsLimbsTheScanHoldsElsewhere) {
  const Eigen::VectorXd beta = Eigen::VectorXd::Zero(body().num_shape_parameters());
  // The left arm down by the side and the right thigh forward, from the rest T-pose.
  Pose truth = Pose::identity(body().skeleton().size());
  truth.rotations[static_cast<std::size_t>(joint("l_shoulder"))] = Eigen::AngleAxisd(-1.3, Eigen::Vector3d::UnitZ());
  truth.rotations[static_cast<std::size_t>(joint("r_hip"))] = Eigen::AngleAxisd(-1.0, Eigen::Vector3d::UnitX());
  const Vertices posed = body().posed_vertices(beta, truth);
  const Scan scan = make_scan(Mesh{posed, body().faces()});
  const Pose start = Pose::identity(body().skeleton().size());
  const double before = rmsd(body().posed_vertices(beta, start), posed);
  const Pose found = search_limbs(body(), beta, start, Similarity{}, scan);
  const double after = rmsd(body().posed_vertices(beta, found), posed);
  // 42 directions are about 30 degrees apart: the limbs land near their place, not on it.
  EXPECT_LT(after, 0.35 * before) << before << " -> " << after;
  // Each limb turned points near its truth: the bone to its child within 35 degrees (its parents
  // are not turned, so its own rotation is its bone's).
  const JointPositions joints = body().joints(beta);
  for (const auto& [root, child] : {std::pair{"l_shoulder", "l_elbow"}, std::pair{"r_hip", "r_knee"}}) {
    const auto r = static_cast<std::size_t>(joint(root));
    const Eigen::Vector3d bone = (joints.row(joint(child)) - joints.row(joint(root))).transpose().normalized();
    const double angle = std::acos(std::clamp((found.rotations[r] * bone).dot(truth.rotations[r] * bone), -1.0, 1.0));
    EXPECT_LT(angle, 35.0 * M_PI / 180.0) << root;
  }
}

TEST(FitBodyModel, FromTheTruePlacementRecoversShapeAndPose) {
  Eigen::VectorXd beta = Eigen::VectorXd::Zero(body().num_shape_parameters());
  beta(0) = 0.8;
  beta(5) = -0.6;
  const Motion walk = procedural_clip("walk", body().skeleton(), body().joints(beta));
  Pose pose = walk.frames[static_cast<std::size_t>(walk.num_frames() / 3)];
  pose.translation.setZero();
  Similarity placement;
  placement.rotation = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitY()).toRotationMatrix();
  placement.translation = Eigen::Vector3d(0.2, 0.0, -0.5);
  const Vertices truth = placement.apply(body().posed_vertices(beta, pose));
  const Scan scan = make_scan(Mesh{truth, body().faces()});
  const SurfaceSearch search(scan);
  BodyFitStart start;
  start.placement = placement;
  const double at_start = rmsd(placement.apply(body().rest_vertices(Eigen::VectorXd::Zero(beta.size()))), truth);
  const BodyFit fit = fit_body_model(body(), scan, search, start);
  EXPECT_LT(rmsd(fit.vertices, truth), 0.005) << "from " << at_start;
  EXPECT_LT(fit.score, 0.003);
  // The vertices are the placement applied to the body posed by the fit's own parameters.
  EXPECT_LT(rmsd(fit.vertices, fit.placement.apply(body().posed_vertices(fit.beta, fit.pose))), 1e-12);
  // The placement steps alone cannot: the shape and the pose do the rest.
  BodyFitOptions rigid;
  rigid.iterations = rigid.rigid_iterations;
  rigid.search_limbs = false;
  const BodyFit placed_only = fit_body_model(body(), scan, search, start, rigid);
  EXPECT_GT(rmsd(placed_only.vertices, truth), 4 * rmsd(fit.vertices, truth));
}

}  // namespace
}  // namespace tstn::geometry
