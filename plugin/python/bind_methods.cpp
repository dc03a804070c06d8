// tstn.methods(), tstn.transfer() and tstn.evaluate() over the registry this module is linked with:
// tstn._core has every method but the networks (whose creation says so), tstn._network all of them.
// tstn/__init__.py picks the module by the method's metadata.
#include "bind_methods.h"

#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/stl.h>

#include "convert.h"
#include "tstn/geometry/bodies/load_body_model.h"
#include "tstn/geometry/core/error.h"
#include "tstn/geometry/motion/joint_map.h"
#include "tstn/geometry/motion/motion_source.h"
#include "tstn/methods/default_model.h"
#include "tstn/methods/evaluate_methods.h"
#include "tstn/methods/registry.h"

namespace tstn::python {

namespace {

py::dict info_dict(const MethodInfo& info) {
  py::dict d;
  d["name"] = info.name;
  d["summary"] = info.summary;
  d["is_network"] = info.is_network;
  d["has_default_model"] = info.has_default_model;
  d["needs_body_parts"] = info.needs_body_parts;
  d["needs_source_rest"] = info.needs_source_rest;
  d["needs_rest_identity"] = info.needs_rest_identity;
  d["in_default_table"] = info.in_default_table;
  d["is_yardstick"] = info.is_yardstick;
  return d;
}

MethodOptions method_options(const std::string& model, const std::string& device, int stride,
                             const std::optional<double>& smoothing, bool per_frame_rest, bool estimate_rest) {
  MethodOptions options;
  options.model = model;
  options.device = device;
  options.stride = stride;
  options.smoothing = smoothing;
  options.per_frame_rest = per_frame_rest;
  options.estimate_source_rest = estimate_rest;
  return options;
}

// What a motion given by name is made with: tstn transfer's defaults (a clip of 3 s).
struct MotionArgs {
  double seconds = 3.0;
  int frames = 0;
  double fps = 30.0;
  bool keep_reference_frame = false;
  std::string joint_map;  // a 'BODY_JOINT SOURCE_JOINT' file over the guessed map (mocap), or empty
  double bvh_unit = 0.0;  // metres per BVH unit; 0 guesses it
};

geometry::MeshSequence transfer(const py::object& identity_arg, const py::object& motion_arg, const std::string& name,
                                const py::object& body_arg, const py::object& source_rest_arg,
                                const py::object& source_beta_arg, const std::string& model, const std::string& device,
                                int stride, const std::optional<double>& smoothing, bool per_frame_rest,
                                bool estimate_rest, int threads, int decimate, const MotionArgs& motion_args,
                                const py::object& progress) {
  const MethodInfo& info = method_info(name);
  MethodOptions options = method_options(model, device, stride, smoothing, per_frame_rest, estimate_rest);
  configure_network_runtime(threads);
  std::optional<Body> body;
  if (!body_arg.is_none()) body = body_from(body_arg, decimate);
  if (info.is_network) {
    options.model = resolve_model(model, body ? body->spec : "", body ? body->decimate : decimate);
  }
  auto need_body = [&](const std::string& what) -> const geometry::BodyModel& {
    if (!body) {
      // A network names the body it was trained on.
      if (!info.is_network) throw InvalidInput(what + ": pass body= (a tstn.Body or a description)");
      const ModelBody trained = model_body(options.model);
      body = Body{geometry::load_body_model(trained.spec, trained.decimate), trained.spec, trained.decimate};
    }
    return *body->model;
  };
  const Eigen::VectorXd source_beta = beta_from(source_beta_arg, "source_beta");
  // An array motion takes the identity's faces; an array identity takes the motion's. A tstn.Mesh or
  // tstn.Sequence is used in place, not copied.
  std::shared_ptr<const geometry::Mesh> identity;
  std::shared_ptr<const geometry::MeshSequence> motion;
  bool posed_on_body = false;  // a clip or mocap posed here on the body at source_beta: its rest is known
  if (!(motion_args.fps > 0) || !std::isfinite(motion_args.fps)) throw InvalidInput("fps must be a positive number");
  if (motion_args.frames < 0) throw InvalidInput("frames must be 0 (all) or more");
  if (py::isinstance<py::array>(motion_arg)) {
    identity = borrow_mesh(identity_arg, "identity");
    motion = borrow_sequence(motion_arg, "motion", identity->F, motion_args.fps);
  } else {
    if (is_path(motion_arg) && geometry::is_motion_to_pose(path_of(motion_arg))) {
      const std::string source = path_of(motion_arg);
      geometry::MotionSourceOptions posing;
      posing.seconds = motion_args.seconds;
      posing.max_frames = motion_args.frames;
      posing.fps = motion_args.fps;
      posing.keep_reference_frame = motion_args.keep_reference_frame;
      posing.bvh_unit = motion_args.bvh_unit;
      if (!motion_args.joint_map.empty()) posing.joint_map = geometry::read_joint_map(motion_args.joint_map);
      motion = std::make_shared<const geometry::MeshSequence>(geometry::load_motion_sequence(
          source,
          [&]() -> const geometry::BodyModel& {
            posed_on_body = true;
            return need_body("posing the motion " + source);
          },
          source_beta, posing));
    } else {
      motion = borrow_sequence(motion_arg, "motion", {}, motion_args.fps);
    }
    identity = borrow_mesh(identity_arg, "identity", motion->F);
  }
  if (motion->F.rows() == 0) {
    throw InvalidInput("the identity and the motion are both bare arrays, so no faces are known",
                       {}, "give the identity as a tstn.Mesh or the motion as a tstn.Sequence");
  }
  // As tstn transfer: the rest given, else (for a network trained on the true rest) the body's for a
  // motion posed on it; dt and cpst take the body's rest at source_beta for any motion.
  const std::optional<geometry::Mesh> source_rest =
      source_rest_arg.is_none() || !(info.needs_source_rest || info.is_network)
          ? std::nullopt
          : std::optional<geometry::Mesh>(mesh_from(source_rest_arg, "source_rest", motion->F));
  const TransferMethod::Ptr method =
      create_method_on_body(name, options, need_body, source_rest, source_beta, "source_rest=", posed_on_body);
  return interruptible(progress, [&](const Report& report) {
    method->set_progress(report);
    return method->transfer(*identity, *motion).sequence;
  });
}

std::vector<geometry::Split> splits_from(const std::vector<std::string>& names) {
  std::vector<geometry::Split> splits;
  for (const auto& s : names) {
    if (s == "train") {
      splits.push_back(geometry::Split::kTrain);
    } else if (s == "val" || s == "validation") {
      splits.push_back(geometry::Split::kValidation);
    } else {
      throw InvalidInput("splits takes \"train\" and \"val\", got \"" + s + "\"");
    }
  }
  if (splits.empty()) throw InvalidInput("splits is empty: give \"train\", \"val\" or both");
  return splits;
}

py::tuple evaluate(const std::string& dataset, const std::vector<std::string>& methods,
                     const std::vector<std::string>& splits, int pairs, int frames, std::uint64_t seed, bool contacts,
                     const std::string& heat_maps, int heat_map_triples, double heat_max, const std::string& title,
                     const std::string& device, int stride, const std::optional<double>& smoothing, bool per_frame_rest,
                     bool estimate_rest, int threads, const py::object& progress) {
  configure_network_runtime(threads);
  eval::EvaluationOptions options;
  options.splits = splits_from(splits);
  if (pairs < 1) throw InvalidInput("pairs must be at least 1");
  options.pairs = pairs;
  options.frames = frames;
  options.seed = seed;
  options.contacts = contacts;
  options.heat_maps = heat_maps;
  options.heat_map_triples = heat_map_triples;
  options.heat_max = heat_max;
  std::vector<MethodSpec> specs;
  for (const auto& m : methods) specs.push_back(parse_method_spec(m));
  if (specs.empty()) specs = default_method_specs();
  const MethodOptions method = method_options("", device, stride, smoothing, per_frame_rest, estimate_rest);
  const eval::EvaluationResult result = interruptible(progress, [&](const Report& report) {
    options.progress = [&report](std::size_t done, std::size_t total, const std::string&) { report(done, total); };
    const eval::EvaluationProtocol protocol(dataset, options);
    return evaluate_methods(protocol, title, specs, method);
  });
  return py::make_tuple(result.table.json(), result.failed);
}

}  // namespace

void define_methods(py::module_& m) {
  m.def(
      "methods",
      [] {
        py::list out;
        for (const auto& info : registered_methods()) out.append(info_dict(info));
        return out;
      },
      "Every registered method and its metadata, in registry order.");
  m.def("transfer",
        [](const py::object& identity, const py::object& motion, const std::string& name, const py::object& body,
           const py::object& source_rest, const py::object& source_beta, const std::string& model,
           const std::string& device, int stride, const std::optional<double>& smoothing, bool per_frame_rest,
           bool estimate_rest, int threads, int decimate, double seconds, int frames, double fps,
           bool keep_reference_frame, const std::optional<std::string>& joint_map, double bvh_unit,
           const py::object& progress) {
          return transfer(identity, motion, name, body, source_rest, source_beta, model, device, stride, smoothing,
                          per_frame_rest, estimate_rest, threads, decimate,
                          MotionArgs{seconds, frames, fps, keep_reference_frame, joint_map.value_or(""), bvh_unit},
                          progress);
        },
        py::arg("identity"), py::arg("motion"), py::arg("method") = "dt", py::kw_only(),
        py::arg("body") = py::none(), py::arg("source_rest") = py::none(), py::arg("source_beta") = py::none(),
        py::arg("model") = "", py::arg("device") = "cpu", py::arg("stride") = 0,
        py::arg("smoothing") = std::optional<double>(), py::arg("per_frame_rest") = false,
        py::arg("estimate_rest") = false, py::arg("threads") = 0,
        py::arg("decimate") = 0, py::arg("seconds") = 3.0, py::arg("frames") = 0, py::arg("fps") = 30.0,
        py::arg("keep_reference_frame") = false, py::arg("joint_map") = std::optional<std::string>(),
        py::arg("bvh_unit") = 0.0, py::arg("progress") = py::none());
  m.def(
      "add_model_folder", [](const std::string& folder) { add_model_folder(folder); }, py::arg("folder"),
      "Searches `folder` for the shipped models after the others (the installation's share/tstn/models).");
  m.def(
      "model_folders",
      [] {
        std::vector<std::string> out;
        for (const auto& f : model_folders()) out.push_back(f.string());
        return out;
      },
      "The folders searched for the shipped models, in order.");
  m.def(
      "uses_network",
      [](const std::vector<std::string>& methods) {
        std::vector<MethodSpec> specs;
        for (const auto& text : methods) specs.push_back(parse_method_spec(text));
        if (specs.empty()) specs = default_method_specs();
        for (const auto& spec : specs) {
          if (spec.spec == "truth") continue;
          if (method_info(spec.spec.substr(0, spec.spec.find(':'))).is_network) return true;
        }
        return false;
      },
      py::arg("methods"), "Whether evaluating these columns (none: the default table) needs a network method.");
  m.def("evaluate_json", &evaluate, py::arg("dataset"), py::arg("methods"), py::arg("splits"), py::arg("pairs"),
        py::arg("frames"), py::arg("seed"), py::arg("contacts"), py::arg("heat_maps"), py::arg("heat_map_triples"),
        py::arg("heat_max"), py::arg("title"), py::arg("device"), py::arg("stride"), py::arg("smoothing"), py::arg("per_frame_rest"),
        py::arg("estimate_rest"), py::arg("threads"), py::arg("progress"));
}

}  // namespace tstn::python
