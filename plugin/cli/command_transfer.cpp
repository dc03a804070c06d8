// tstn transfer: an identity takes a motion, with a trained model (the shipped one by default).
#include <torch/torch.h>

#include "cli.h"
#include "command.h"
#include "tstn/default_model.h"
#include "input.h"
#include "tstn/error.h"
#include "tstn/geometry/load_body_model.h"
#include "tstn/geometry/mesh_io.h"
#include "tstn/geometry/motion_source.h"
#include "tstn/geometry/sequence_io.h"
#include "tstn/log.h"
#include "tstn/network/inference.h"
#include "tstn/network/runtime.h"
#include "tstn/network/trainer.h"

namespace tstn::cli {
namespace {

void describe(po::options_description& options, po::positional_options_description&) {
  options.add_options()
      ("model", po::value<std::string>(), "checkpoint (default: the shipped model, or $TSTN_MODEL)")
      ("identity", po::value<std::string>(), "the identity's mesh, in any pose, with the template's connectivity")
      ("identity-beta", po::value<std::string>(), "or: the identity's shape parameters on the model's body")
      ("motion", po::value<std::string>()->required(),
       "a mesh sequence (folder, pattern, list), or a procedural clip, .bvh or AMASS .npz posed on the body")
      ("source-beta", po::value<std::string>()->default_value(""), "shape of the body that performs a clip or mocap")
      ("body", po::value<std::string>(), "the body for clips and mocap (default: the model's)")
      ("decimate", po::value<int>(), "its decimation (default: the model's)")
      ("frames", po::value<int>()->default_value(0), "clips and mocap: at most this many frames (0: all)")
      ("seconds", po::value<double>()->default_value(3.0), "length of a procedural clip")
      ("out,o", po::value<std::string>()->required(), "output sequence: a folder, frame pattern or .txt list")
      ("frame-pattern", po::value<std::string>()->default_value("frame_%04d.ply"), "frame file names")
      ("stride", po::value<int>()->default_value(0), "frames between windows (0: half a window)")
      ("threads", po::value<int>()->default_value(0), "intra-op threads (0: all cores)")
      ("device", po::value<std::string>()->default_value("cpu"), "cpu, cuda, cuda:N or auto");
}

int run(const po::variables_map& vm, CommandContext& context) {
  const int threads = vm["threads"].as<int>();
  network::configure_cpu_runtime(threads);
  std::filesystem::path model_path = vm.count("model") ? std::filesystem::path(vm["model"].as<std::string>())
                                                       : default_model_path();
  if (model_path.empty()) {
    throw IoError("no model was given and the shipped one was not found", {std::string("data/models/") + kDefaultModelName},
                  "pass --model, set TSTN_MODEL, or train one (see the README)");
  }
  const network::LoadedModel model = network::load_model(model_path, vm["device"].as<std::string>());
  geometry::BodyModel::Ptr body;
  auto need_body = [&]() -> const geometry::BodyModel& {
    if (!body) {
      const std::string spec = vm.count("body") ? vm["body"].as<std::string>() : model.info.body;
      if (spec.empty()) throw InvalidInput("the model does not say which body it was trained on", {model_path.string()}, "pass --body");
      body = geometry::load_body_model(spec, vm.count("decimate") ? vm["decimate"].as<int>() : model.info.decimate);
    }
    return *body;
  };

  // The motion: a mesh sequence, or a motion posed on the body.
  const std::string source = vm["motion"].as<std::string>();
  geometry::MeshSequence motion;
  const std::string ext = std::filesystem::path(source).extension().string();
  const bool posed = ext == ".bvh" || ext == ".npz" || !geometry::is_sequence_source(source) ||
                     !std::filesystem::exists(source);
  if (posed && !(ext == ".txt" || ext == ".lst" || source.find('%') != std::string::npos)) {
    const geometry::BodyModel& b = need_body();
    geometry::MotionSourceOptions m;
    m.max_frames = vm["frames"].as<int>();
    m.seconds = vm["seconds"].as<double>();
    const Eigen::VectorXd beta = beta_from(vm["source-beta"].as<std::string>());
    const geometry::Motion mo = geometry::load_motion(source, b, m);
    motion = geometry::animate(b, beta, geometry::body_poses(mo, b, beta), m.fps);
  } else {
    motion = geometry::read_sequence(source);
  }

  geometry::Vertices identity;
  if (vm.count("identity")) {
    identity = geometry::read_mesh(vm["identity"].as<std::string>()).V;
  } else if (vm.count("identity-beta")) {
    identity = need_body().rest_vertices(beta_from(vm["identity-beta"].as<std::string>()));
  } else {
    throw po::error("give --identity MESH or --identity-beta B0,B1,...");
  }
  network::InferenceOptions inference;
  inference.stride = vm["stride"].as<int>();
  inference.device = vm["device"].as<std::string>();
  const geometry::MeshSequence out = network::transfer_sequence(model.generator, identity, motion, inference, &model.faces);
  geometry::SequenceWriteOptions write;
  write.frame_pattern = vm["frame-pattern"].as<std::string>();
  const std::string target = vm["out"].as<std::string>();
  const auto paths = geometry::write_sequence(target, out, write);
  context.out << "wrote " << paths.size() << " frames to " << target << " (model " << model_path.string() << ")\n";
  return kSuccess;
}

}  // namespace

Command transfer_command() {
  return {"transfer", "give an identity the motion of a sequence, with a trained model", describe, run,
          "--identity MESH | --identity-beta B --motion SOURCE --out TARGET [--model M.pt]"};
}

}  // namespace tstn::cli
