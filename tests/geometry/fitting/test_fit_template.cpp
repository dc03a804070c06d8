// Fitting the template to scans with a known answer: a shaped, posed, turned and moved body whose
// true vertex positions are known, remeshed to another topology, noisy, holed or sampled as a cloud,
// and checked vertex by vertex against the truth. Then the bad inputs.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "fitting_body.h"
#include "tstn/geometry/bodies/procedural_body.h"
#include "tstn/geometry/core/error.h"
#include "tstn/geometry/fitting/fit_template.h"
#include "tstn/geometry/fitting/synthetic_scan.h"
#include "tstn/geometry/mesh/normals.h"
#include "tstn/geometry/mesh/primitives.h"
#include "tstn/geometry/mesh/topology_report.h"
#include "tstn/geometry/motion/procedural_clips.h"
#include "test_support.h"

namespace tstn::geometry {
namespace {
using test::expect_error;

const ProceduralBody& body() { return test::fitting_body(); }

struct Truth {
  Eigen::VectorXd beta;
  Pose pose;
  Similarity placement;
  Mesh mesh;  // the template's vertex order: the answer
};

// Taller, slimmer, with a belly, mid-stride with the arms down (75 degrees from the rest T-pose),
// turned by `yaw` about the vertical and moved.
Truth truth(double yaw = 0.6) {
  Truth t;
  t.beta = Eigen::VectorXd::Zero(body().num_shape_parameters());
  t.beta(0) = 0.8;
  t.beta(5) = -0.6;
  t.beta(6) = 0.7;
  const Motion walk = procedural_clip("walk", body().skeleton(), body().joints(t.beta));
  t.pose = walk.frames[static_cast<std::size_t>(walk.num_frames() / 3)];
  t.pose.translation.setZero();
  t.placement.rotation = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()).toRotationMatrix();
  t.placement.translation = Eigen::Vector3d(0.4, -0.1, 1.5);
  t.mesh = Mesh{t.placement.apply(body().posed_vertices(t.beta, t.pose)), body().faces()};
  return t;
}

double rmsd(const Vertices& a, const Vertices& b) { return std::sqrt((a - b).rowwise().squaredNorm().mean()); }

TEST(FitTemplate, CleanRemeshedScanGivesTheTrueVerticesBack) {
  const Truth t = truth();
  const Scan scan = synthetic_scan(t.mesh, {});
  ASSERT_NE(scan.points.rows(), t.mesh.V.rows());  // another topology and vertex order
  const FitTemplateResult r = fit_template(body(), scan);
  EXPECT_TRUE((r.fitted.F.array() == body().faces().array()).all());
  EXPECT_LT(rmsd(r.fitted.V, t.mesh.V), 0.003);
  EXPECT_LT(rmsd(r.body_fit.V, t.mesh.V), 0.003);
  EXPECT_FALSE(r.report.poor) << r.report.problem;
  EXPECT_LT(r.report.scan_to_template.p95, 0.003);
  EXPECT_GT(r.report.coverage, 0.99);
  EXPECT_EQ(r.report.residual.size(), body().num_vertices());
  // The identity at rest is the true shape at rest, up to where the placement put it.
  const Vertices rest = body().rest_vertices(t.beta);
  const Eigen::RowVector3d offset = r.rest.V.colwise().mean() - rest.colwise().mean();
  const Vertices fitted_rest = r.rest.V.rowwise() - offset;
  EXPECT_LT(rmsd(fitted_rest, rest), 0.004);
}

TEST(FitTemplate, NoisyScanWithHolesStaysWithinEightMillimetres) {
  const Truth t = truth();
  SyntheticScanOptions o;
  o.noise = 0.002;
  o.hole_fraction = 0.1;
  const Scan scan = synthetic_scan(t.mesh, o);
  ASSERT_GT(topology_report(scan.faces, scan.points.rows()).boundary_edges, 0);
  const FitTemplateResult r = fit_template(body(), scan);
  EXPECT_LT(rmsd(r.fitted.V, t.mesh.V), 0.008);
  EXPECT_FALSE(r.report.poor) << r.report.problem;
  // The holes show as template vertices far from the scan: the residual sees them.
  EXPECT_GT(r.report.template_to_scan.max, 0.01);
}

TEST(FitTemplate, PointCloudWithoutNormalsStaysWithinEightMillimetres) {
  const Truth t = truth(-2.2);  // facing away, the other side of the turn
  SyntheticScanOptions o;
  o.cloud_points = 20000;
  const Scan scan = synthetic_scan(t.mesh, o);
  EXPECT_TRUE(scan.is_point_cloud());
  EXPECT_FALSE(scan.oriented);
  const FitTemplateResult r = fit_template(body(), scan);
  EXPECT_LT(rmsd(r.fitted.V, t.mesh.V), 0.008);
  EXPECT_FALSE(r.report.poor) << r.report.problem;
}

TEST(FitTemplate, ZUpScanIsFoundUpright) {
  // Scanners and the CMU Character Creator clips have Z up: turn the truth a quarter about X.
  Truth t = truth(0.3);
  const Eigen::Matrix3d tilt = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  t.mesh.V = t.mesh.V * tilt.transpose();
  const FitTemplateResult r = fit_template(body(), synthetic_scan(t.mesh, {}));
  EXPECT_LT(rmsd(r.fitted.V, t.mesh.V), 0.003);
}

TEST(FitTemplate, NonrigidIcpFitsWhatTheShapeSpaceCannot) {
  // A 2.5 cm bulge on the upper back: no shape parameter makes it, so the body fit leaves it and
  // non-rigid ICP must take it up.
  Truth t = truth();
  const Vertices N = vertex_normals(t.mesh.V, t.mesh.F);
  const int chest = body().skeleton().find("chest");
  Eigen::Index centre = -1;
  for (Eigen::Index v = 0; v < t.mesh.V.rows(); ++v) {
    if (body().part_labels()[static_cast<std::size_t>(v)] != chest) continue;
    // The back: the normal points against the body's turned forward (+Z turned by the yaw).
    const Eigen::Vector3d forward = t.placement.rotation * Eigen::Vector3d::UnitZ();
    if (centre < 0 || N.row(v).dot(forward) < N.row(centre).dot(forward)) centre = v;
  }
  ASSERT_GE(centre, 0);
  for (Eigen::Index v = 0; v < t.mesh.V.rows(); ++v) {
    const double d = (t.mesh.V.row(v) - t.mesh.V.row(centre)).norm();
    t.mesh.V.row(v) += 0.025 * std::exp(-d * d / (2 * 0.06 * 0.06)) * N.row(v);
  }
  const FitTemplateResult r = fit_template(body(), synthetic_scan(t.mesh, {}));
  const double before = rmsd(r.body_fit.V, t.mesh.V), after = rmsd(r.fitted.V, t.mesh.V);
  EXPECT_LT(after, before);
  const double bump_before = (r.body_fit.V.row(centre) - t.mesh.V.row(centre)).norm();
  const double bump_after = (r.fitted.V.row(centre) - t.mesh.V.row(centre)).norm();
  EXPECT_LT(bump_after, 0.5 * bump_before) << "at the bulge's centre: body fit " << bump_before << " m, after " << bump_after << " m";
  std::printf("bulge: rmsd %.2f -> %.2f mm, centre %.2f -> %.2f mm\n", 1e3 * before, 1e3 * after, 1e3 * bump_before, 1e3 * bump_after);
}

TEST(FitTemplate, UnposeInvertsThePoseAndPlacementButKeepsTheSize) {
  const Truth t = truth();
  Similarity placement = t.placement;
  placement.scale = 1.2;
  const Vertices posed = placement.apply(body().posed_vertices(t.beta, t.pose));
  const Vertices rest = unpose(body(), t.beta, t.pose, placement, posed);
  EXPECT_LT((rest - 1.2 * body().rest_vertices(t.beta)).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(FitTemplate, ABoxIsFlaggedPoorNotPassedOff) {
  Mesh box = make_cube(1.0);
  box.V.col(1) *= 1.7;  // a body's height
  SyntheticScanOptions o;
  o.edge_length = 0.05;
  // The stages are reported in order, each once, a poor fit's as well.
  FitTemplateOptions options;
  std::vector<std::string> stages;
  options.progress = [&stages](int done, int total, const std::string& stage) {
    EXPECT_EQ(done, static_cast<int>(stages.size()) + 1);
    EXPECT_EQ(total, kFitStages);
    stages.push_back(stage);
  };
  const FitTemplateResult r = fit_template(body(), synthetic_scan(box, o), options);
  EXPECT_TRUE(r.report.poor);
  EXPECT_NE(r.report.problem.find("from the fitted body"), std::string::npos) << r.report.problem;
  EXPECT_EQ(stages, (std::vector<std::string>{"initial alignment", "facing 1", "facing 2", "body fit", "refinement", "report"}));
}

// A line covers every point the template puts on it: only the other direction, the body off the
// scan, tells (issue 28: 1,000 points on a 1.7 m line once fitted as a needle, "poor: false").
TEST(FitTemplate, ALineIsFlaggedPoorNotPassedOff) {
  Vertices line = Vertices::Zero(1000, 3);
  line.col(1) = Eigen::VectorXd::LinSpaced(1000, 0.0, 1.7);
  const FitTemplateResult r = fit_template(body(), make_scan(line, Vertices(), "line"));
  EXPECT_TRUE(r.report.poor);
  // The body off the line, or the needle's shape, which no person has.
  EXPECT_TRUE(r.report.problem.find("from the scan on average") != std::string::npos ||
              r.report.problem.find("outside the procedural body's range") != std::string::npos)
      << r.report.problem;
  EXPECT_GT(r.report.template_to_scan.mean, FitReportOptions{}.poor_template_mean);
}

// A sparse cloud of a body is a good fit: its template-to-scan distances are mostly the gaps between
// the samples (every third vertex of the body, 2 mm of noise, once flagged "lies 3.3 cm from the
// scan on average (limit 2 cm)" with 3 mm from scan to template).
TEST(FitTemplate, ASparseCloudOfABodyIsNotFlaggedPoor) {
  const Mesh rest = body().rest_mesh(Eigen::VectorXd());
  Vertices sparse((rest.V.rows() + 2) / 3, 3);
  for (Eigen::Index i = 0; i < sparse.rows(); ++i) sparse.row(i) = rest.V.row(3 * i);
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 0.002);
  for (Eigen::Index i = 0; i < sparse.rows(); ++i) {
    for (int k = 0; k < 3; ++k) sparse(i, k) += noise(rng);
  }
  const FitTemplateResult r = fit_template(body(), make_scan(sparse, Vertices(), "sparse cloud"));
  EXPECT_FALSE(r.report.poor) << r.report.problem;
  EXPECT_LT(r.report.scan_to_template.mean, 0.006);
  EXPECT_GT(r.report.template_to_scan.mean, FitReportOptions{}.poor_template_mean);  // the gaps alone
}

TEST(FitReport, AShapeOutsideTheBodysRangeIsPoor) {
  const auto ranges = body().shape_parameter_ranges();
  ASSERT_EQ(static_cast<int>(ranges.size()), body().num_shape_parameters());
  const FitReportOptions options;
  Eigen::VectorXd beta = Eigen::VectorXd::Zero(body().num_shape_parameters());
  beta(5) = ranges[5].lo;  // at the edge: a person
  FitReport good;
  judge_shape(body(), beta, options, good);
  EXPECT_FALSE(good.poor) << good.problem;

  beta(5) = -8.5;  // the needle's girth
  FitReport needle;
  judge_shape(body(), beta, options, needle);
  EXPECT_TRUE(needle.poor);
  EXPECT_NE(needle.problem.find("girth is -8.5"), std::string::npos) << needle.problem;
  EXPECT_NE(needle.problem.find("[-3, 3]"), std::string::npos) << needle.problem;

  // A report already poor keeps its first reason.
  FitReport box;
  box.poor = true;
  box.problem = "the box's";
  judge_shape(body(), beta, options, box);
  EXPECT_EQ(box.problem, "the box's");
}

TEST(FitTemplate, BadScansGetClearErrors) {
  expect_error<InvalidInput>([] { fit_template(body(), Scan{}); }, {"0 points", "too few"});
  expect_error<InvalidInput>([] { make_scan(Mesh{}, "empty.ply"); }, {"empty.ply", "no vertices"});
  Truth t = truth();
  t.mesh.V *= 1000.0;  // millimetres
  Scan scan = make_scan(t.mesh, "mm.ply");
  expect_error<InvalidInput>([&] { fit_template(body(), scan); }, {"mm.ply", "not a body in metres", "--scan-scale 0.001"});
  t.mesh.V /= 1e5;  // a centimetre tall
  scan = make_scan(t.mesh, "tiny.ply");
  expect_error<InvalidInput>([&] { fit_template(body(), scan); }, {"tiny.ply", "--scan-scale 100"});
  // Issue 29, defect 28: all points at one place, or near 1e300, once got --scan-scale inf or 0.
  for (const double value : {0.5, 1e300}) {
    Mesh same = t.mesh;
    same.V.setConstant(value);
    if (value > 1) same.V.col(0).setLinSpaced(same.V.rows(), 1e299, 1e300);
    const std::string message = expect_error<InvalidInput>([&] { fit_template(body(), make_scan(same, "odd.ply")); },
                                                           {"odd.ply", "no size a scale can fix"});
    EXPECT_EQ(message.find("--scan-scale"), std::string::npos) << message;
    EXPECT_EQ(message.find("ScanReadOptions"), std::string::npos) << message;
  }
}

TEST(SurfaceSearch, HitsOnAHolesRimAreMarked) {
  // Two triangles of a unit square, open all round: beyond an edge the hit is on the rim.
  Mesh square;
  square.V.resize(4, 3);
  square.V << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0;
  square.F.resize(2, 3);
  square.F << 0, 1, 2, 0, 2, 3;
  const SurfaceSearch search(make_scan(square));
  const SurfaceHit inside = search.closest(Eigen::Vector3d(0.3, 0.6, 0.5));
  EXPECT_FALSE(inside.on_border);
  EXPECT_NEAR(inside.squared_distance, 0.25, 1e-12);
  EXPECT_NEAR(inside.normal.z(), 1.0, 1e-12);
  // On the diagonal, an inner edge: not a rim.
  EXPECT_FALSE(search.closest(Eigen::Vector3d(0.5, 0.5, 0.2)).on_border);
  EXPECT_TRUE(search.closest(Eigen::Vector3d(0.5, -0.4, 0.0)).on_border);   // beyond an edge
  EXPECT_TRUE(search.closest(Eigen::Vector3d(1.3, 1.2, 0.1)).on_border);    // beyond a corner
  // A cloud answers with its nearest point.
  const SurfaceSearch cloud(make_scan(square.V, Vertices(), "cloud"));
  const SurfaceHit near = cloud.closest(Eigen::Vector3d(0.9, 0.8, 0.1));
  EXPECT_EQ(near.nearest, 2);
  EXPECT_FALSE(near.on_border);
}

TEST(Scan, CloudNormalsAreEstimatedWhereMissing) {
  // Points on a sphere: the estimated normal is radial, up to its sign.
  const Mesh sphere = make_icosphere(3);
  Vertices given = Vertices::Zero(sphere.V.rows(), 3);
  given.row(0) = 2.0 * sphere.V.row(0);  // one given normal, not unit: it is normalised, not re-estimated
  const Scan scan = make_scan(sphere.V, given, "sphere");
  EXPECT_FALSE(scan.oriented);
  EXPECT_NEAR(scan.normals.row(0).dot(sphere.V.row(0)), 1.0, 1e-12);
  for (Eigen::Index i = 1; i < sphere.V.rows(); ++i) EXPECT_GT(std::abs(scan.normals.row(i).dot(sphere.V.row(i))), 0.98);
  expect_error<InvalidInput>([&] { make_scan(sphere.V, Vertices::Zero(3, 3), "bad"); }, {"bad", "normals"});
}

}  // namespace
}  // namespace tstn::geometry
