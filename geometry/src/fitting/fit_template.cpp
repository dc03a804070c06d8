#include "tstn/geometry/fitting/fit_template.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "tstn/geometry/core/error.h"
#include "tstn/geometry/core/log.h"
#include "tstn/geometry/core/timing.h"
#include "tstn/geometry/mesh/bounding_box.h"
#include "tstn/geometry/motion/joint_map.h"

namespace tstn::geometry {
namespace {

// Refuses a scan that cannot be a body in metres, suggesting the power of ten that would make it one.
void check_scale(const Scan& scan, const Vertices& rest) {
  if (scan.points.rows() < 30) {
    throw InvalidInput("the scan has " + std::to_string(scan.points.rows()) + " points, too few to fit a body to",
                       {scan.name}, "give a scan of the whole body");
  }
  const double scan_size = bounding_box(scan.points).extent().norm();
  const double body_size = bounding_box(rest).extent().norm();
  const double ratio = scan_size / body_size;
  if (ratio > 1.0 / 3.0 && ratio < 3.0) return;
  std::ostringstream what, hint;
  what << "the scan is " << scan_size << " m across its bounding box and the body " << body_size
       << " m: it is not a body in metres";
  // All points at one place, or coordinates near 1e300, have no scale that helps: the hint once
  // said --scan-scale inf or 0, which are refused (issue 29, defect 28).
  const double suggestion = std::pow(10.0, std::round(-std::log10(ratio)));
  if (!(scan_size > 0) || !std::isfinite(scan_size) || !std::isfinite(suggestion) || !(suggestion > 0) ||
      suggestion < 1e-6 || suggestion > 1e6) {
    hint << "its points span no size a scale can fix (all at one place, or beyond any unit); check that the file "
            "holds a scan";
  } else {
    hint << "give the scale that brings it to metres (--scan-scale " << suggestion << ")";
    if (ratio > 3.0) hint << "; a scan in millimetres takes 0.001";
  }
  throw InvalidInput(what.str(), {scan.name}, hint.str());
}

// Starting poses: the rest pose, and the upper arms lowered to 45 and 10 degrees from straight down
// when the rest pose holds them higher. Scans are mostly taken in a T, an A or a relaxed pose, and
// ICP does not swing an arm down by 80 degrees on its own: nothing near the raised arm pulls it.
std::vector<Pose> starting_poses(const BodyModel& body) {
  const Skeleton& skeleton = body.skeleton();
  std::vector<Pose> poses{Pose::identity(skeleton.size())};
  const SkeletonAnchors anchors = find_anchors(skeleton);
  const JointPositions P = body.joints(Eigen::VectorXd());
  for (double target_degrees : {45.0, 10.0}) {
    Pose pose = Pose::identity(skeleton.size());
    bool changed = false;
    for (int side = 0; side < 2; ++side) {
      const int arm = anchors.upper_arm[side], forearm = anchors.forearm[side];
      if (arm < 0 || forearm < 0) continue;
      const Eigen::Vector3d dir = (P.row(forearm) - P.row(arm)).transpose().normalized();
      const Eigen::Vector3d down = -Eigen::Vector3d::UnitY();
      const double from_down = std::acos(std::clamp(dir.dot(down), -1.0, 1.0));
      const double turn = from_down - target_degrees * M_PI / 180.0;
      const Eigen::Vector3d axis = dir.cross(down);
      if (turn <= 0.1 || axis.norm() < 1e-6) continue;
      pose.rotations[static_cast<std::size_t>(arm)] = Eigen::Quaterniond(Eigen::AngleAxisd(turn, axis.normalized()));
      changed = true;
    }
    if (changed) poses.push_back(pose);
  }
  return poses;
}

}  // namespace

Vertices unpose(const BodyModel& body, const Eigen::VectorXd& beta, const Pose& pose, const Similarity& placement,
                const Vertices& posed) {
  const auto A = skinning_transforms(body.skeleton(), body.joints(beta), pose);
  const SkinWeights& W = body.skin_weights();
  const Vertices local = placement.inverse().apply(posed);
  Vertices rest(posed.rows(), 3);
  for (Eigen::Index v = 0; v < posed.rows(); ++v) {
    Eigen::Matrix<double, 3, 4> blend = Eigen::Matrix<double, 3, 4>::Zero();
    for (SkinWeights::InnerIterator it(W, v); it; ++it) blend += it.value() * A[static_cast<std::size_t>(it.col())].matrix().topRows<3>();
    rest.row(v) = blend.leftCols<3>().partialPivLu().solve(local.row(v).transpose() - blend.col(3)).transpose();
  }
  // The placement's scale is the person's size, not a pose: it stays.
  return placement.scale * rest;
}

FitTemplateResult fit_template(const BodyModel& body, const Scan& scan, const FitTemplateOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const Vertices mean_rest = body.rest_vertices(Eigen::VectorXd());
  check_scale(scan, mean_rest);
  FitTemplateResult r;
  // The starting pose whose best placement explains the scan best.
  const std::vector<Pose> poses = starting_poses(body);
  InitialAlignment alignment;
  std::size_t start_pose = 0;
  for (std::size_t k = 0; k < poses.size(); ++k) {
    const InitialAlignment a = initial_alignment(body.posed_vertices(Eigen::VectorXd(), poses[k]), scan, o.alignment);
    log::debug("fit: starting pose ", k, ": ", a.candidates, " placements tried; best ", a.best.score, " m, other facing ",
              a.other_facing.score, " m");
    if (k == 0 || a.best.score < alignment.best.score) {
      alignment = a;
      start_pose = k;
    }
  }
  r.seconds.alignment = seconds_since(t0);
  int stages = 0;
  const auto stage_done = [&](const std::string& stage) {
    if (o.progress) o.progress(++stages, kFitStages, stage);
  };
  stage_done("initial alignment");

  const auto t1 = std::chrono::steady_clock::now();
  const SurfaceSearch search(scan);
  BodyFitOptions first = o.body;
  first.iterations = std::min(o.body.iterations, o.facing_iterations);
  BodyFit fits[2];
  const AlignmentCandidate* facings[2] = {&alignment.best, &alignment.other_facing};
  for (int k = 0; k < 2; ++k) {
    BodyFitStart start;
    start.placement = facings[k]->transform;
    start.pose = poses[start_pose];
    fits[k] = fit_body_model(body, scan, search, start, first);
    log::debug("fit: facing ", k, " after ", fits[k].iterations, " steps: ", fits[k].score, " m");
    stage_done("facing " + std::to_string(k + 1));
  }
  BodyFit fit = fits[0].score <= fits[1].score ? fits[0] : fits[1];
  r.body_iterations = fit.iterations;
  if (o.body.iterations > first.iterations) {
    BodyFitOptions rest = o.body;
    rest.iterations = o.body.iterations - first.iterations;
    rest.rigid_iterations = 0;
    rest.search_limbs = false;  // done in the first run
    rest.start_sigma = o.body.start_sigma * std::pow(o.body.sigma_decay, first.iterations);  // go on shrinking
    const BodyFit more = fit_body_model(body, scan, search, {fit.placement, fit.beta, fit.pose}, rest);
    r.body_iterations += more.iterations;
    fit = more;
  }
  r.seconds.body = seconds_since(t1);
  stage_done("body fit");
  r.beta = fit.beta;
  r.pose = fit.pose;
  r.placement = fit.placement;
  r.body_fit = Mesh{fit.vertices, body.faces()};

  const auto t2 = std::chrono::steady_clock::now();
  r.fitted = r.body_fit;
  if (o.refine) {
    const NonrigidIcpResult refined = nonrigid_icp(r.body_fit, scan, search, o.refinement);
    r.fitted.V = refined.vertices;
    r.refinement_iterations = refined.iterations;
  }
  r.seconds.refinement = seconds_since(t2);
  stage_done("refinement");
  r.rest = Mesh{unpose(body, r.beta, r.pose, r.placement, r.fitted.V), body.faces()};

  const auto t3 = std::chrono::steady_clock::now();
  r.report = fit_report(r.fitted, scan, search, o.report);
  judge_shape(body, r.beta, o.report, r.report);
  r.seconds.report = seconds_since(t3);
  r.seconds.total = seconds_since(t0);
  if (r.report.poor) log::warn("fit of ", scan.name, " is poor: ", r.report.problem);
  stage_done("report");
  return r;
}

}  // namespace tstn::geometry
