// tstn fit: the body's template fitted to a scan of any topology (a mesh or a point cloud), written
// in the template's own vertex order, with a report of how well it explains the scan. Exit 0 for a
// good fit; 1 for one the report flags poor (the files are written all the same, so that the heat
// map shows where; --accept-poor makes it 0) and for input it cannot use (a scan it cannot read, say);
// 2 for bad arguments.
#include <iomanip>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli.h"
#include "command.h"
#include "input.h"
#include "tstn/evaluation/report/heat_map.h"
#include "tstn/geometry/bodies/load_body_model.h"
#include "tstn/geometry/core/atomic_file.h"
#include "tstn/geometry/fitting/fit_template.h"
#include "tstn/geometry/io/mesh_io.h"

namespace tstn::cli {
namespace {

void describe(po::options_description& options, po::positional_options_description&) {
  options.add_options()
      ("body", po::value<std::string>()->default_value(kDefaultBody), "procedural[:VERTICES], makehuman:FOLDER or smpl:FILE.npz")
      ("decimate", po::value<int>()->default_value(0), "decimate the body's template to this many vertices (0: no)")
      ("scan", po::value<std::string>()->required(), "the scan: an .obj, .ply, .off or .stl mesh, or a .ply or .pcd point cloud")
      ("out,o", po::value<std::string>()->required(), "the fitted template (.obj, .ply, .off or .stl), on the scan")
      ("rest", po::value<std::string>(), "also write the fitted identity at rest (what dt and cpst take)")
      ("heat-map", po::value<std::string>(), "also write a PLY of each template vertex's distance to the scan")
      ("report", po::value<std::string>(), "also write the report as JSON to this file")
      ("json", "print the report as JSON instead of text")
      ("accept-poor", "exit 0 even when the report flags the fit poor");
  add_fit_options(options);
}

std::string mm(double metres) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(2) << 1e3 * metres << " mm";
  return out.str();
}

nlohmann::json summary_json(const geometry::DistanceSummary& s) {
  return {{"mean", s.mean}, {"p95", s.p95}, {"max", s.max}, {"count", s.count}};
}

nlohmann::json report_json(const geometry::BodyModel& body, const std::string& body_spec, const geometry::Scan& scan,
                           const geometry::FitTemplateResult& r, const std::vector<std::string>& outputs) {
  nlohmann::json beta = nlohmann::json::object();
  const auto names = body.shape_parameter_names();
  for (Eigen::Index k = 0; k < r.beta.size(); ++k) beta[names[static_cast<std::size_t>(k)]] = r.beta(k);
  const Eigen::Vector3d t = r.placement.translation;
  return {{"scan", scan.name},
          {"scan_points", scan.points.rows()},
          {"scan_is_point_cloud", scan.is_point_cloud()},
          {"body", body_spec},
          {"template_vertices", body.num_vertices()},
          {"scan_to_template", summary_json(r.report.scan_to_template)},
          {"template_to_scan", summary_json(r.report.template_to_scan)},
          {"coverage", r.report.coverage},
          {"coverage_tolerance", r.report.coverage_tolerance},
          {"poor", r.report.poor},
          {"problem", r.report.problem},
          {"beta", beta},
          {"scale", r.placement.scale},
          {"translation", {t.x(), t.y(), t.z()}},
          {"body_iterations", r.body_iterations},
          {"refinement_iterations", r.refinement_iterations},
          {"seconds", {{"alignment", r.seconds.alignment}, {"body", r.seconds.body}, {"refinement", r.seconds.refinement},
                       {"report", r.seconds.report}, {"total", r.seconds.total}}},
          {"outputs", outputs}};
}

void print_text(std::ostream& out, const geometry::BodyModel& body, const std::string& body_spec, const geometry::Scan& scan,
                const geometry::FitTemplateResult& r) {
  const geometry::FitReport& rep = r.report;
  out << "fitted " << body_spec << " (" << body.num_vertices() << " vertices) to " << scan.name << " ("
      << (scan.is_point_cloud() ? "point cloud, " : "mesh, ") << scan.points.rows() << " points) in " << std::fixed
      << std::setprecision(1) << r.seconds.total << " s\n";
  out << "  scan to template: mean " << mm(rep.scan_to_template.mean) << ", 95% " << mm(rep.scan_to_template.p95) << ", max "
      << mm(rep.scan_to_template.max) << "\n";
  out << "  template to scan: mean " << mm(rep.template_to_scan.mean) << ", 95% " << mm(rep.template_to_scan.p95) << ", max "
      << mm(rep.template_to_scan.max) << "\n";
  out << "  coverage: " << std::setprecision(1) << 100.0 * rep.coverage << " % of the scan within " << mm(rep.coverage_tolerance)
      << "\n";
  out << "  shape:";
  const auto names = body.shape_parameter_names();
  for (Eigen::Index k = 0; k < r.beta.size(); ++k) {
    out << (k ? ", " : " ") << names[static_cast<std::size_t>(k)] << " " << std::setprecision(3) << r.beta(k);
  }
  out << "; scale " << std::setprecision(4) << r.placement.scale << "\n";
  if (rep.poor) out << "  POOR FIT: " << rep.problem << "\n";
}

int run(const po::variables_map& vm, CommandContext& context) {
  const std::string body_spec = vm["body"].as<std::string>();
  const geometry::BodyModel::Ptr body = geometry::load_body_model(body_spec, vm["decimate"].as<int>());
  const std::string out = vm["out"].as<std::string>();
  require_distinct_files(vm, {"scan"}, {"out", "rest", "heat-map", "report"});
  geometry::mesh_format_from_path(out);  // refuse a bad extension before the work
  const geometry::Scan scan = geometry::read_scan(vm["scan"].as<std::string>(), scan_read_options_from(vm));
  const geometry::FitTemplateResult r = fit_with_progress(*body, scan, vm, context.err);
  std::vector<std::string> outputs{out};
  geometry::write_mesh(out, r.fitted);
  if (vm.count("rest")) {
    outputs.push_back(vm["rest"].as<std::string>());
    geometry::write_mesh(outputs.back(), r.rest);
  }
  if (vm.count("heat-map")) {
    outputs.push_back(vm["heat-map"].as<std::string>());
    eval::write_heat_map_ply(outputs.back(), r.fitted, r.report.residual);
  }
  const nlohmann::json report = report_json(*body, body_spec, scan, r, outputs);
  const auto dump = [&report] { return report.dump(2, ' ', false, nlohmann::json::error_handler_t::replace); };
  if (vm.count("report")) {
    geometry::write_file_atomically(vm["report"].as<std::string>(), [&](std::ostream& o) { o << dump() << "\n"; });
  }
  if (vm.count("json")) {
    context.out << dump() << "\n";
  } else {
    print_text(context.out, *body, body_spec, scan, r);
    for (const std::string& o : outputs) context.out << "wrote " << o << "\n";
  }
  return r.report.poor && !vm.count("accept-poor") ? kFailure : kSuccess;
}

}  // namespace

Command fit_command() {
  return {"fit", "fit the body's template to a scan of any topology (exit 1 when the fit is poor)", describe, run,
          "--scan MESH|CLOUD --out FITTED [--body SPEC --rest FILE --heat-map FILE.ply --json]"};
}

}  // namespace tstn::cli
