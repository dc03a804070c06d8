// tstn demo: the main path on built-in defaults, with no data on the machine: the procedural body,
// a small dataset of identities x procedural motions with soft-tissue dynamics, one sequence
// exported as meshes, a rendered preview, and, with the shipped model, a shape transfer scored
// against the ground truth and drawn beside it (transfer.png, and every frame in transfer.gif).
#include <filesystem>
#include <optional>

#include "cli.h"
#include "command.h"
#include "progress.h"
#include "tstn/evaluation/metrics/rmsd.h"
#include "tstn/evaluation/report/render.h"
#include "tstn/geometry/bodies/load_body_model.h"
#include "tstn/geometry/core/atomic_file.h"
#include "tstn/geometry/core/error.h"
#include "tstn/geometry/core/log.h"
#include "tstn/geometry/dataset/dataset.h"
#include "tstn/geometry/dataset/dataset_reader.h"
#include "tstn/geometry/io/sequence_io.h"
#include "tstn/geometry/mesh/centroid.h"
#include "tstn/geometry/mesh/topology_report.h"
#include "tstn/geometry/motion/motion_source.h"
#include "tstn/methods/default_model.h"
#include "tstn/methods/registry.h"
#include "tstn/network/model/checkpoint.h"
#include "tstn/network/model/runtime.h"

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

// A small dataset of the body: 3 training and 1 validation identities, walking and jumping.
geometry::DatasetSpec write_demo_dataset(const std::string& body_spec, int frames, const std::filesystem::path& dataset,
                                         CommandContext& context) {
  geometry::DatasetPlanOptions plan;
  plan.body = body_spec;
  plan.train_identities = 3;
  plan.validation_identities = 1;
  plan.motions = {"walk", "jump"};
  plan.frames_per_motion = frames;
  plan.seed = 2026;  // other identities than the shipped model's dataset (seed 1) holds
  const geometry::DatasetSpec spec = geometry::plan_dataset(plan);
  Progress progress(context.err, "generate", Progress::stderr_is_terminal(), log::level() > log::Level::kInfo);
  geometry::generate_dataset(spec, dataset, [&progress](const geometry::DatasetProgress& p) {
    progress.update(p.done, p.total, p.current);
  }, /*replace=*/true);
  progress.finish();
  return spec;
}

// One sequence exported as meshes and the identities rendered; returns the jump's motion index.
int export_and_preview(const geometry::DatasetReader& reader, const geometry::DatasetSpec& spec,
                       const std::filesystem::path& out, std::ostream& o) {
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
  return jump;
}

// The validation identity (a shape the shipped model has not seen) takes the first training
// identity's jump (a clip it has) through the registry's tstn method; the ground truth is that
// identity posed by the same motion. Scores are root-aligned, as the network sees frames.
void transfer_step(const geometry::DatasetReader& reader, const geometry::DatasetSpec& spec, int jump, int frames,
                   const std::string& body_spec, const std::filesystem::path& model_path,
                   const std::filesystem::path& out, std::ostream& o) {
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
  MethodOptions tstn_options;
  tstn_options.model = model_path.string();
  geometry::MeshSequence result;
  try {
    const auto method = create_method("tstn", tstn_options);
    method->set_source_rest(reader.rest_mesh(0));  // the dataset knows the source's rest: no fit needed
    result = method->transfer(reader.rest_mesh(val), motion).sequence;
  } catch (const InvalidInput& e) {
    // A procedural template rebuilt on another machine could differ from the one the model knows.
    o << "  transfer:  skipped: " << e.what() << "\n";
    return;
  }
  const std::string transferred = (out / "val00_takes_train00_jump").string();
  geometry::write_sequence(transferred, result);
  geometry::MeshSequence copy = truth;
  for (auto& V : copy.frames) V = reader.rest_mesh(val).V;
  auto rmsd_cm = [&truth](const geometry::MeshSequence& s) {
    return eval::rmsd(geometry::align_centroids(truth, s), truth).mean * 100;
  };
  o << "  transfer:  " << transferred << " with " << model_path.string() << "\n"
    << "             RMSD to the ground truth " << rmsd_cm(result) << " cm; identity copied " << rmsd_cm(copy)
    << " cm; pose copied " << rmsd_cm(motion) << " cm\n";
  // A contact sheet of the transfer: the first, middle and last frames, each a row of the pose
  // source, the transfer and the ground truth.
  std::vector<std::vector<eval::RenderItem>> rows;
  const int last = result.num_frames() - 1;
  for (const int f : {0, last / 2, last}) {
    const auto k = static_cast<std::size_t>(f);
    rows.push_back({{{motion.frames[k], motion.F}, {}}, {{result.frames[k], result.F}, {}}, {{truth.frames[k], truth.F}, {}}});
  }
  eval::RenderOptions render;
  render.width = 1200;
  render.height = 400;
  const std::filesystem::path sheet = out / "transfer.png";
  eval::write_png(sheet, eval::render_rows(rows, render));
  o << "  render:    " << sheet.string() << " (frames 0, " << last / 2 << " and " << last
    << ": the pose source, the transfer, the ground truth)\n";
  // The same three, every frame, through one camera.
  render.width = 600;
  render.height = 300;
  const eval::FrameRenderer animation(
      [&](int t) {
        const auto k = static_cast<std::size_t>(t);
        return std::vector<eval::RenderItem>{
            {{motion.frames[k], motion.F}, {}}, {{result.frames[k], result.F}, {}}, {{truth.frames[k], truth.F}, {}}};
      },
      result.num_frames(), render);
  const std::filesystem::path gif = out / "transfer.gif";
  eval::write_gif(gif, animation.num_frames(), [&animation](int t) { return animation.draw(t); }, result.fps > 0 ? result.fps : 30.0);
  o << "  animation: " << gif.string() << " (every frame: the pose source, the transfer, the ground truth)\n";
}

int run(const po::variables_map& vm, CommandContext& context) {
  const int frames = vm["frames"].as<int>();
  if (frames < 4 || frames > 10000) throw po::invalid_option_value("--frames (4 to 10000)");
  const std::filesystem::path model_path =
      vm.count("model") ? std::filesystem::path(vm["model"].as<std::string>()) : default_model_path();
  std::optional<network::CheckpointInfo> model;
  if (!model_path.empty() && (vm.count("model") || vm["vertices"].as<int>() == 0)) {
    model = network::load_model(model_path).info;
  }
  const int vertices = vm["vertices"].as<int>();
  std::string body_spec = "procedural:" + std::to_string(vertices > 0 ? vertices : 2000);
  if (model && vertices == 0) body_spec = model->body;
  if (vertices != 0 && (vertices < 500 || vertices > 15000)) throw po::invalid_option_value("--vertices (500 to 15000)");
  const std::filesystem::path out = vm["out"].as<std::string>();
  geometry::create_folder(out);
  std::ostream& o = context.out;

  const std::filesystem::path dataset = out / "dataset";
  const geometry::DatasetSpec spec = write_demo_dataset(body_spec, frames, dataset, context);
  const geometry::DatasetReader reader(dataset);
  reader.verify();
  const auto topo = geometry::topology_report(reader.faces(), reader.num_vertices());
  o << "tstn demo: built-in defaults, no data needed\n"
    << "  body:      procedural, " << reader.num_vertices() << " vertices, " << reader.faces().rows()
    << " triangles, watertight: " << (topo.is_watertight() ? "yes" : "no") << "\n"
    << "  dataset:   " << dataset.string() << ": " << reader.num_identities() << " identities ("
    << reader.identities(geometry::Split::kTrain).size() << " training), " << reader.num_motions()
    << " motions of " << frames << " frames, with soft-tissue dynamics; checksums verified\n";
  const int jump = export_and_preview(reader, spec, out, o);
  if (!model) {
    o << "  transfer:  skipped: no model found (train one, see the README, or pass --model)\n";
    return kSuccess;
  }
  transfer_step(reader, spec, jump, frames, body_spec, model_path, out, o);
  return kSuccess;
}

}  // namespace

Command demo_command() {
  return {"demo", "run the main path on built-in defaults, with no data needed", describe, run,
          "[--out DIR] [--frames N]"};
}

}  // namespace tstn::cli
