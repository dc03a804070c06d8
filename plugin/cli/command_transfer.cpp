// tstn transfer: an identity takes a motion, with any registered method: the network (the shipped
// model by default), the single-frame network, deformation transfer, contact-preserving transfer or a
// copy yardstick.
#include <algorithm>
#include <optional>

#include <nlohmann/json.hpp>

#include "cli.h"
#include "command.h"
#include "input.h"
#include "progress.h"
#include "tstn/geometry/bodies/load_body_model.h"
#include "tstn/geometry/core/error.h"
#include "tstn/geometry/core/log.h"
#include "tstn/geometry/core/median.h"
#include "tstn/geometry/fitting/fit_template.h"
#include "tstn/geometry/io/mesh_io.h"
#include "tstn/geometry/io/point_cloud_io.h"
#include "tstn/geometry/io/sequence_io.h"
#include "tstn/geometry/motion/motion_source.h"
#include "tstn/methods/default_model.h"
#include "tstn/methods/registry.h"

namespace tstn::cli {
namespace {

void describe(po::options_description& options, po::positional_options_description&) {
  options.add_options()
      ("method", po::value<std::string>()->default_value("tstn"), method_name_list().c_str())
      ("model", po::value<std::string>(),
       "tstn, npt: checkpoint (tstn default: $TSTN_MODEL, else the shipped model trained on --body and "
       "--decimate, else the procedural one)")
      ("identity", po::value<std::string>(), "the identity's mesh (networks: any pose; dt, cpst: the source's rest pose)")
      ("identity-beta", po::value<std::string>(), "or: the identity's shape parameters on the body, at rest")
      ("fit", "fit the body's template to --identity first: a scan of any topology, mesh or point cloud (tstn fit)")
      ("motion", po::value<std::string>()->required(),
       "a mesh sequence (folder, pattern, list, .npz), or a procedural clip (walk, run, ...), random:SEED, .bvh or "
       "AMASS .npz posed on the body")
      ("joint-map", po::value<std::string>(), "mocap: 'BODY_JOINT SOURCE_JOINT' lines over the guessed joint map")
      ("keep-reference-frame", "BVH: keep frame 0 when it is a reference pose held before the take (CMU's T-pose; "
       "dropped by default, with a note)")
      ("source-rest", po::value<std::string>(), "the moving body's rest mesh: dt and cpst need it, and networks trained "
       "with --given-rest (the shipped procedural model) take it instead of fitting it (default: the body's at "
       "--source-beta, for a motion posed on it; dt and cpst take that for a mesh sequence too)")
      ("source-beta", po::value<std::string>()->default_value(""), "shape of the body that performs a clip or mocap")
      ("body", po::value<std::string>(), "the body for clips, mocap and cpst's body parts (default: the model's)")
      ("decimate", po::value<int>(), "its decimation (default: the model's)")
      ("frames", po::value<int>()->default_value(0), "clips and mocap: at most this many frames (0: all)")
      ("seconds", po::value<double>()->default_value(3.0), "length of a procedural clip")
      ("out,o", po::value<std::string>()->required(), "output sequence: a folder, frame pattern, .txt list, .npz (numpy) or .glb (glTF, animated)")
      ("frame-pattern", po::value<std::string>()->default_value("frame_%04d.ply"), "frame file names")
      ("json", "print what was written, with the timings, as JSON instead of text")
      ("stride", po::value<int>()->default_value(0), "networks: frames between windows (0: half a window)")
      ("smooth", po::value<double>(),
       "networks: the correction to the pose low-passed over time, Gaussian sigma in frames (0: off; default: 0 "
       "for carry-source models such as the shipped ones, 2 for others and with --per-frame-rest, 0 for an "
       "identity with another vertex count than the motion's)")
      ("per-frame-rest", "carry-source networks trained on the estimate: estimate the source's rest from each frame "
       "alone, as in training (default: once, from frames spread over the whole motion; a model trained with "
       "--given-rest takes --source-rest or the body's for a motion posed on it, and fits it otherwise)")
      ("estimate-rest", "carry-source networks: estimate the source's rest once from the motion even where it is "
       "known (--source-rest, a motion posed on --body)")
      ("threads", po::value<int>()->default_value(0), "intra-op threads (0: all cores)")
      ("device", po::value<std::string>()->default_value("cpu"), "networks: cpu, cuda, cuda:N or auto");
  add_fit_options(options);
}

// The identity's mesh. A point cloud is refused with the way out, --fit; so is a mesh in another
// topology by the methods that need the motion's (TransferMethod::transfer).
geometry::Mesh read_identity(const std::string& path) {
  const auto cloud = [&path] {
    return InvalidInput("the identity is a point cloud, not a mesh", {path},
                        "pass --fit to fit the body's template to it first (tstn fit shows how well it fits)");
  };
  if (!geometry::is_mesh_path(path) && geometry::is_point_cloud_path(path)) throw cloud();
  geometry::MeshReadOptions read;
  read.allow_point_cloud = true;
  geometry::Mesh identity = geometry::read_mesh(path, read);
  if (identity.F.rows() == 0) throw cloud();
  return identity;
}

// The scan fitted with the body's template, at rest. A poor fit stops the transfer: its identity
// would be wrong.
geometry::FitTemplateResult fitted_identity(const std::string& path, const geometry::BodyModel& body,
                                            const po::variables_map& vm, std::ostream& err) {
  const geometry::Scan scan = geometry::read_scan(path, scan_read_options_from(vm));
  geometry::FitTemplateResult fit = fit_with_progress(body, scan, vm, err);
  if (fit.report.poor) {
    throw InvalidInput("the body's template does not fit the scan: " + fit.report.problem, {path},
                       "run tstn fit on it with --heat-map to see where, check its units (--scan-scale) and up (--up), or pass "
                       "--partial-scan for a scan of part of a body");
  }
  log::info("fitted the template to ", path, ": scan to template mean ", 1e3 * fit.report.scan_to_template.mean, " mm, 95% ",
            1e3 * fit.report.scan_to_template.p95, " mm, in ", fit.seconds.total, " s");
  return fit;
}

int run(const po::variables_map& vm, CommandContext& context) {
  const std::string name = vm["method"].as<std::string>();
  const auto known = method_names();
  if (std::find(known.begin(), known.end(), name) == known.end()) {
    throw po::invalid_option_value("--method " + name + " (known: " + method_name_list() + ")");
  }
  const MethodInfo& info = method_info(name);
  // The light front runs the other methods itself, without libtorch (front.cpp).
  if (info.is_network && context.hand_off) return context.hand_off();
  configure_network_runtime(vm["threads"].as<int>());
  MethodOptions options;
  options.device = vm["device"].as<std::string>();
  options.stride = vm["stride"].as<int>();
  if (vm.count("smooth")) options.smoothing = vm["smooth"].as<double>();
  options.per_frame_rest = vm.count("per-frame-rest") > 0;
  options.estimate_source_rest = vm.count("estimate-rest") > 0;
  if (options.per_frame_rest && options.estimate_source_rest) {
    throw po::error("--per-frame-rest and --estimate-rest are two ways to estimate the rest: give one");
  }
  std::string body_spec;
  int decimate = vm.count("decimate") ? vm["decimate"].as<int>() : 0;
  if (info.is_network) {
    // --model, else $TSTN_MODEL, else the shipped model trained on --body (with --decimate), else
    // the default one. The model names the body it was trained on: clips and identities default to it.
    options.model = resolve_model(vm.count("model") ? vm["model"].as<std::string>() : "",
                                  vm.count("body") ? vm["body"].as<std::string>() : "", decimate);
    const ModelBody trained = model_body(options.model);
    body_spec = trained.spec;
    if (!vm.count("decimate")) decimate = trained.decimate;
  }
  if (vm.count("body")) body_spec = vm["body"].as<std::string>();
  geometry::BodyModel::Ptr body;
  auto need_body = [&](const std::string& what) -> const geometry::BodyModel& {
    if (!body) {
      if (body_spec.empty()) throw po::error(what + ": pass --body (the " + name + " method does not name one)");
      body = geometry::load_body_model(body_spec, decimate);
    }
    return *body;
  };

  require_distinct_files(vm, {"identity", "motion", "source-rest", "model"}, {"out"});
  const std::string source = vm["motion"].as<std::string>();
  const Eigen::VectorXd source_beta = beta_from(vm["source-beta"].as<std::string>());
  geometry::MotionSourceOptions motion_options;
  motion_options.max_frames = vm["frames"].as<int>();
  motion_options.seconds = vm["seconds"].as<double>();
  motion_options.keep_reference_frame = vm.count("keep-reference-frame") > 0;
  if (vm.count("joint-map")) motion_options.joint_map = geometry::read_joint_map(vm["joint-map"].as<std::string>());
  bool posed_on_body = false;  // a clip or mocap, posed by tstn on the body at source_beta: its rest is known
  const geometry::MeshSequence motion = geometry::load_motion_sequence(
      source,
      [&]() -> const geometry::BodyModel& {
        posed_on_body = true;
        return need_body("posing the motion " + source);
      },
      source_beta,
      motion_options);

  geometry::Mesh identity;
  std::optional<geometry::FitTemplateResult> fit;
  if (vm.count("fit") && !vm.count("identity")) throw po::error("--fit fits the template to --identity SCAN: give one");
  if (vm.count("identity") && vm.count("fit")) {
    fit = fitted_identity(vm["identity"].as<std::string>(), need_body("--fit"), vm, context.err);
    identity = fit->rest;
  } else if (vm.count("identity")) {
    identity = read_identity(vm["identity"].as<std::string>());
  } else if (vm.count("identity-beta")) {
    identity = need_body("--identity-beta").rest_mesh(beta_from(vm["identity-beta"].as<std::string>()));
  } else {
    throw po::error("give --identity MESH or --identity-beta B0,B1,...");
  }
  const std::string source_rest_file = vm.count("source-rest") ? vm["source-rest"].as<std::string>() : "";
  std::optional<geometry::Mesh> source_rest;
  if (!source_rest_file.empty() && (info.needs_source_rest || info.is_network)) {
    source_rest = geometry::read_mesh(source_rest_file);
  }
  const TransferMethod::Ptr method = create_method_on_body(name, options, need_body, source_rest, source_beta,
                                                           "--source-rest MESH", posed_on_body, source_rest_file);
  if (source_rest && info.is_network) {
    method->prepare();
    if (!method->uses_source_rest()) {
      log::warn("--source-rest is not used: ", vm.count("estimate-rest") ? "--estimate-rest fits the rest instead"
                                                                          : "the model was not trained on the source's "
                                                                            "true rest (tstn train --given-rest) and "
                                                                            "estimates it");
    }
  }
  Progress progress(context.err, "transfer", Progress::stderr_is_terminal(), log::level() > log::Level::kInfo);
  method->set_progress([&progress](std::size_t done, std::size_t total) { progress.update(done, total); });
  const TransferResult result = method->transfer(identity, motion);
  progress.finish();
  geometry::SequenceWriteOptions write;
  write.frame_pattern = vm["frame-pattern"].as<std::string>();
  const std::string target = vm["out"].as<std::string>();
  geometry::write_sequence(target, result.sequence, write);
  if (vm.count("json")) {
    nlohmann::ordered_json j = {{"output", target},
                                {"method", name},
                                {"model", info.is_network ? nlohmann::ordered_json(options.model) : nlohmann::ordered_json()},
                                {"frames", result.sequence.num_frames()},
                                {"vertices", result.sequence.num_vertices()},
                                {"faces", result.sequence.F.rows()},
                                {"fps", result.sequence.fps},
                                {"seconds", {{"total", result.timings.total_seconds},
                                             {"prepare", result.timings.prepare_seconds},
                                             {"frame_median", result.timings.frame_seconds.empty()
                                                                  ? 0.0 : geometry::median(result.timings.frame_seconds)}}}};
    if (fit) {
      j["fit"] = {{"scan", vm["identity"].as<std::string>()},
                  {"scan_to_template_mean_m", fit->report.scan_to_template.mean},
                  {"scan_to_template_p95_m", fit->report.scan_to_template.p95},
                  {"template_to_scan_mean_m", fit->report.template_to_scan.mean},
                  {"seconds", fit->seconds.total}};
    }
    context.out << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
    return kSuccess;
  }
  context.out << "wrote " << result.sequence.num_frames() << " frames to " << target << " (" << name;
  if (info.is_network) context.out << ", model " << options.model;
  context.out << ", " << result.timings.total_seconds << " s)\n";
  return kSuccess;
}

}  // namespace

Command transfer_command() {
  return {"transfer", "give an identity the motion of a sequence (any method of --method)", describe, run,
          "--identity MESH|--identity SCAN --fit|--identity-beta B --motion SEQ|CLIP|BVH --out DIR [--method NAME]"};
}

}  // namespace tstn::cli
