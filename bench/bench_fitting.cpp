// tstn bench fitting: fitting the template to scans with a known answer (geometry/fitting), on the
// MakeHuman body decimated to 2000 vertices and on the full body (the procedural body at --sizes
// when the shared data is absent). For each scan kind (clean and remeshed; 2 mm noise with 10 % of the
// surface cut away; a cloud of 20,000 points without normals) it prints the fitted template's
// RMSD against the truth, the fit's wall time, and how a transfer from the fitted identity compares
// with one from the true template, for dt and, where a shipped model fits the body, tstn.
#include <algorithm>
#include <filesystem>
#include <iomanip>
#include <sstream>

#include "bench_report.h"
#include "cli.h"
#include "bench_suites.h"
#include "tstn/evaluation/metrics/rmsd.h"
#include "tstn/geometry/bodies/load_body_model.h"
#include "tstn/geometry/core/error.h"
#include "tstn/geometry/fitting/fit_template.h"
#include "tstn/geometry/fitting/synthetic_scan.h"
#include "tstn/geometry/mesh/centroid.h"
#include "tstn/geometry/motion/motion_source.h"
#include "tstn/geometry/motion/procedural_clips.h"
#include "tstn/methods/default_model.h"
#include "tstn/methods/registry.h"
#include "tstn/network/model/checkpoint.h"
#include "tstn/network/model/runtime.h"

namespace tstn::cli {
namespace {

struct Case {
  const char* name;
  geometry::SyntheticScanOptions scan;
  double target_mm;
};

std::vector<Case> cases() {
  Case clean{"clean", {}, 3.0};
  Case holes{"noise_holes", {}, 8.0};
  holes.scan.noise = 0.002;
  holes.scan.hole_fraction = 0.1;
  Case cloud{"cloud", {}, 8.0};
  cloud.scan.cloud_points = 20000;
  return {clean, holes, cloud};
}

// A shape away from the mean in every parameter, within MakeHuman's sliders (it clamps 0.5 + beta to
// [0, 1]).
Eigen::VectorXd some_shape(const geometry::BodyModel& body, double sign) {
  Eigen::VectorXd beta = Eigen::VectorXd::Zero(body.num_shape_parameters());
  for (Eigen::Index k = 0; k < beta.size(); ++k) beta(k) = sign * (k % 2 ? -0.25 : 0.35) / (1.0 + 0.2 * static_cast<double>(k));
  return beta;
}

// "4.21 s (median of 3, 4.10 to 4.40)"
std::string seconds(const Timing& t) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(2) << t.median_ms / 1e3 << " s";
  if (t.count > 1) out << " (median of " << t.count << ", " << t.min_ms / 1e3 << " to " << t.max_ms / 1e3 << ")";
  return out.str();
}

double mm(double metres) { return 1e3 * metres; }

// The per-frame RMSD of a transfer against the truth, both centroid-aligned, averaged: millimetres.
double transfer_rmsd(const geometry::MeshSequence& truth, const geometry::MeshSequence& out) {
  return mm(eval::rmsd(truth, geometry::align_centroids(truth, out)).mean);
}

// Poses of a walk on the body: the procedural clip on the procedural body, CMU 01_01 (retargeted)
// on the others. Every `step`-th frame, at most `count`.
std::vector<geometry::Pose> walk_poses(const geometry::BodyModel& body, const std::filesystem::path& data, int step, int count) {
  std::vector<geometry::Pose> all;
  if (body.name() == "procedural") {
    all = geometry::procedural_clip("walk", body.skeleton(), body.joints(Eigen::VectorXd()), {4.0}).frames;
  } else {
    all = geometry::body_poses(geometry::load_motion((data / "mocap" / "cmu" / "01_01.bvh").string(), body), body, Eigen::VectorXd());
  }
  std::vector<geometry::Pose> out;
  for (std::size_t f = 0; f < all.size() && static_cast<int>(out.size()) < count; f += static_cast<std::size_t>(step)) {
    out.push_back(all[f]);
    out.back().translation.setZero();
  }
  return out;
}

// The shipped model trained on this body, or empty.
std::string shipped_model_for(const std::string& spec, int decimate) {
  for (const auto& path : shipped_model_paths()) {
    const network::CheckpointInfo info = network::load_model(path).info;
    if (same_body(info.body, info.decimate, spec, decimate)) return path.string();
  }
  return {};
}

void fit_body(Report& report, const std::string& spec, int decimate, const std::string& tag, int repeats,
              const std::filesystem::path& data, std::ostream& out) {
  const geometry::BodyModel::Ptr body = geometry::load_body_model(spec, decimate);
  out << tag << " (" << body->num_vertices() << " vertices";
  out << "; targets: RMSD <= 3 mm clean, <= 8 mm noisy and holed or a cloud; time <= "
      << (body->num_vertices() <= 3000 ? "10" : "60") << " s):\n";
  report.figure(tag + "/vertices", body->num_vertices());
  // The truth: a shaped body mid-stride, turned and moved; the scan has its own topology.
  const Eigen::VectorXd beta = some_shape(*body, 1.0);
  const std::vector<geometry::Pose> walk = walk_poses(*body, data, 4, 30);
  const geometry::Pose& pose = walk[walk.size() / 2];
  geometry::Similarity placed;
  placed.rotation = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitY()).toRotationMatrix();
  placed.translation = Eigen::Vector3d(0.3, 0.0, -1.2);
  const geometry::Mesh truth{placed.apply(body->posed_vertices(beta, pose)), body->faces()};
  for (const Case& c : cases()) {
    const geometry::Scan scan = geometry::synthetic_scan(truth, c.scan);
    geometry::FitTemplateResult fit;
    const Timing t = time_ms(0, repeats, [&] { fit = geometry::fit_template(*body, scan); });
    const double body_rmsd = mm(eval::rmsd(fit.body_fit.V, truth.V)), rmsd = mm(eval::rmsd(fit.fitted.V, truth.V));
    out << "  " << std::left << std::setw(12) << c.name << std::right << std::setw(6) << scan.points.rows() << " points: RMSD "
        << std::setprecision(2) << rmsd << " mm (body fit " << body_rmsd << ", target " << c.target_mm << "), scan to template p95 "
        << mm(fit.report.scan_to_template.p95) << " mm, " << seconds(t) << (fit.report.poor ? " POOR: " + fit.report.problem : "")
        << "\n";
    const std::string key = tag + "/" + c.name;
    report.figure(key + "/scan_points", scan.points.rows());
    report.figure(key + "/rmsd_mm", rmsd);
    report.figure(key + "/body_fit_rmsd_mm", body_rmsd);
    report.figure(key + "/scan_to_template_p95_mm", mm(fit.report.scan_to_template.p95));
    report.figure(key + "/poor", fit.report.poor);
    report.figure(key + "/time", to_json(t));
  }

  // Transfer after fitting: an identity at rest, scanned (remeshed), fitted, then given 30 frames of
  // a walk by each method; against the same from the true template.
  const Eigen::VectorXd identity_beta = some_shape(*body, -1.0);
  const geometry::Mesh identity = body->rest_mesh(identity_beta);
  const geometry::FitTemplateResult fit = geometry::fit_template(*body, geometry::synthetic_scan(identity, {}));
  geometry::MeshSequence motion, expected;
  motion.F = expected.F = body->faces();
  for (const geometry::Pose& p : walk) {
    motion.frames.push_back(body->posed_vertices(Eigen::VectorXd(), p));
    expected.frames.push_back(body->posed_vertices(identity_beta, p));
  }
  std::vector<std::pair<std::string, std::string>> methods = {{"dt", ""}};
  if (const std::string model = shipped_model_for(spec, decimate); !model.empty()) methods.emplace_back("tstn", model);
  out << "  transfer of " << motion.num_frames() << " walk frames onto a remeshed identity scan, fitted (target: within 1.2x of the true template's RMSD):\n";
  for (const auto& [name, model] : methods) {
    MethodOptions options;
    options.model = model;
    auto run = [&](const geometry::Mesh& who) {
      const TransferMethod::Ptr method = create_method(name, options);
      if (method->needs_source_rest()) method->set_source_rest(body->rest_mesh(Eigen::VectorXd()));
      return method->transfer(who, motion).sequence;
    };
    const double from_truth = transfer_rmsd(expected, run(identity)), from_fit = transfer_rmsd(expected, run(fit.rest));
    out << "    " << std::left << std::setw(5) << name << std::right << " from the true template " << from_truth
        << " mm, from the fitted scan " << from_fit << " mm: " << from_fit / from_truth << "x\n";
    report.figure(tag + "/transfer/" + name + "/from_truth_mm", from_truth);
    report.figure(tag + "/transfer/" + name + "/from_fit_mm", from_fit);
    report.figure(tag + "/transfer/" + name + "/ratio", from_fit / from_truth);
  }
}

}  // namespace

int fitting_suite(const po::variables_map& vm, CommandContext& context) {
  namespace fs = std::filesystem;
  network::configure_cpu_runtime(vm["threads"].as<int>());
  Report report(context.out, "fitting", vm["json"].as<bool>());
  std::ostream& out = report.text();
  out << std::fixed;
  const int repeats = std::max(1, std::min(vm["repeats"].as<int>(), 3));
  const fs::path data = vm["data"].as<std::string>();
  std::error_code ec;
  if (fs::is_directory(data / "makehuman", ec)) {
    const std::string mh = "makehuman:" + (data / "makehuman").string();
    fit_body(report, mh, 2000, "makehuman_2000", repeats, data, out);
    fit_body(report, mh, 0, "makehuman", repeats, data, out);
  } else {
    out << "makehuman: no " << (data / "makehuman").string() << " (pass --data); the procedural body at --sizes instead\n";
    report.figure("makehuman_skipped", "no " + (data / "makehuman").string());
    for (const int n : int_list(vm["sizes"].as<std::string>(), "sizes", 500)) {
      fit_body(report, "procedural:" + std::to_string(n), 0, "procedural_" + std::to_string(n), repeats, data, out);
    }
  }
  report.finish();
  return kSuccess;
}

}  // namespace tstn::cli
