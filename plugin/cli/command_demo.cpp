// tstn demo: the main path on built-in defaults, with no data on the machine: the procedural body,
// a small dataset of identities x procedural motions with soft-tissue dynamics, one sequence
// exported as meshes, a rendered preview, and, with the shipped model, a shape transfer scored
// against the ground truth.
#include <filesystem>
#include <optional>

#include "cli.h"
#include "command.h"
#include "progress.h"
#include "tstn/default_model.h"
#include "tstn/eval/render.h"
#include "tstn/error.h"
#include "tstn/eval/rmsd.h"
#include "tstn/geometry/load_body_model.h"
#include "tstn/geometry/motion_source.h"
#include "tstn/network/inference.h"
#include "tstn/network/runtime.h"
#include "tstn/network/trainer.h"
#include "tstn/geometry/dataset.h"
#include "tstn/geometry/dataset_reader.h"
#include "tstn/geometry/sequence_io.h"
#include "tstn/geometry/topology_report.h"
#include "tstn/log.h"

namespace tstn::cli {
namespace {

void describe(po::options_description& options, po::positional_options_description&) {
  options.add_options()
      ("out", po::value<std::string>()->default_value("tstn-demo"), "folder for the demo's output")
      ("frames", po::value<int>()->default_value(24), "frames of each motion")
      ("vertices", po::value<int>()->default_value(0),
       "resolution of the procedural body (0: the shipped model's, else 2000)")
      ("model", po::value<std::string>(), "model for the transfer step (default: the shipped one)");
}

int run(const po::variables_map& vm, CommandContext& context) {
  const int frames = vm["frames"].as<int>();
  if (frames < 4 || frames > 10000) throw po::invalid_option_value("--frames (4 to 10000)");
  const std::filesystem::path model_path =
      vm.count("model") ? std::filesystem::path(vm["model"].as<std::string>()) : default_model_path();
  std::optional<network::LoadedModel> model;
  if (!model_path.empty() && (vm.count("model") || vm["vertices"].as<int>() == 0)) {
    model = network::load_model(model_path);
  }
  int vertices = vm["vertices"].as<int>();
  std::string body_spec = "procedural:" + std::to_string(vertices > 0 ? vertices : 2000);
  if (model && vertices == 0) body_spec = model->info.body;
  if (vertices != 0 && (vertices < 500 || vertices > 15000)) throw po::invalid_option_value("--vertices (500 to 15000)");
  const std::filesystem::path out = vm["out"].as<std::string>();
  std::filesystem::create_directories(out);
  std::ostream& o = context.out;

  geometry::DatasetPlanOptions plan;
  plan.body = body_spec;
  plan.train_identities = 3;
  plan.validation_identities = 1;
  plan.motions = {"walk", "jump"};
  plan.frames_per_motion = frames;
  plan.seed = 2026;  // other identities than the shipped model's dataset (seed 1) holds
  const geometry::DatasetSpec spec = geometry::plan_dataset(plan);
  const std::filesystem::path dataset = out / "dataset";
  Progress progress(context.err, "generate", Progress::stderr_is_terminal(), log::level() > log::Level::kInfo);
  geometry::generate_dataset(spec, dataset, [&progress](const geometry::DatasetProgress& p) {
    progress.update(p.done, p.total, p.current);
  }, /*replace=*/true);
  progress.finish();

  const geometry::DatasetReader reader(dataset);
  reader.verify();
  const auto topo = geometry::topology_report(reader.faces(), reader.num_vertices());
  o << "tstn demo: built-in defaults, no data needed\n"
    << "  body:      procedural, " << reader.num_vertices() << " vertices, " << reader.faces().rows()
    << " triangles, watertight: " << (topo.is_watertight() ? "yes" : "no") << "\n"
    << "  dataset:   " << dataset.string() << ": " << reader.num_identities() << " identities ("
    << reader.identities(geometry::Split::kTrain).size() << " training), " << reader.num_motions()
    << " motions of " << frames << " frames, with soft-tissue dynamics; checksums verified\n";

  const std::string sequence = (out / "train00_jump").string();
  int jump = 0;
  while (spec.motions[static_cast<std::size_t>(jump)].name != "jump") ++jump;
  geometry::write_sequence(sequence, reader.sequence(0, jump));
  o << "  exported:  " << sequence << " (train00 jumping, PLY frames)\n";

  std::vector<eval::RenderItem> items;
  for (int i = 0; i < reader.num_identities(); ++i) items.push_back({reader.rest_mesh(i), {}});
  eval::RenderOptions render;
  render.width = 1200;
  render.height = 600;
  const std::filesystem::path png = out / "identities.png";
  eval::write_png(png, eval::render(items, render));
  o << "  preview:   " << png.string() << " (the identities at rest)\n";

  if (!model) {
    o << "  transfer:  skipped: no model found (train one, see the README, or pass --model)\n";
    return kSuccess;
  }
  // The validation identity (a shape the shipped model has not seen) takes the first training
  // identity's jump (a clip it has); the ground truth is that identity posed by the same motion.
  network::configure_cpu_runtime(0);
  const auto body = geometry::load_body_model(body_spec);
  const int val = reader.identities(geometry::Split::kValidation).front();
  const auto& vspec = spec.identities[static_cast<std::size_t>(val)];
  const Eigen::VectorXd beta = Eigen::Map<const Eigen::VectorXd>(vspec.beta.data(), static_cast<Eigen::Index>(vspec.beta.size()));
  const geometry::MeshSequence motion = reader.sequence(0, jump);
  geometry::MotionSourceOptions mo;
  mo.max_frames = frames;
  mo.seconds = frames / 30.0;
  const geometry::Motion clip = geometry::load_motion("jump", *body, mo);
  const geometry::MeshSequence truth = geometry::animate(*body, beta, geometry::body_poses(clip, *body, beta), 30.0);
  geometry::MeshSequence result;
  try {
    result = network::transfer_sequence(model->generator, reader.rest_mesh(val).V, motion, {}, &model->faces);
  } catch (const InvalidInput& e) {
    // A procedural template rebuilt on another machine could differ from the one the model knows.
    o << "  transfer:  skipped: " << e.what() << "\n";
    return kSuccess;
  }
  const std::string transferred = (out / "val00_takes_train00_jump").string();
  geometry::write_sequence(transferred, result);
  // Scores without the root: each frame centred, as the network sees it.
  auto centred = [](geometry::MeshSequence s) {
    for (auto& V : s.frames) V.rowwise() -= V.colwise().mean();
    return s;
  };
  geometry::MeshSequence copy = truth;
  for (auto& V : copy.frames) V = reader.rest_mesh(val).V;
  o << "  transfer:  " << transferred << " with " << model_path.string() << "\n"
    << "             RMSD to the ground truth " << eval::rmsd(centred(result), centred(truth)).mean * 100
    << " cm; identity copied " << eval::rmsd(centred(copy), centred(truth)).mean * 100 << " cm; pose copied "
    << eval::rmsd(centred(motion), centred(truth)).mean * 100 << " cm\n";
  return kSuccess;
}

}  // namespace

Command demo_command() {
  return {"demo", "run the main path on built-in defaults, with no data needed", describe, run,
          "[--out DIR] [--frames N]"};
}

}  // namespace tstn::cli
