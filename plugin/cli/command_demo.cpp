// tstn demo: the main path on built-in defaults, with no data on the machine. It grows as the
// library does; today: the procedural body, a small dataset of identities x procedural motions
// with soft-tissue dynamics, one sequence exported as meshes, and a rendered preview.
#include <filesystem>

#include "cli.h"
#include "command.h"
#include "progress.h"
#include "tstn/eval/render.h"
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
      ("vertices", po::value<int>()->default_value(2000), "resolution of the procedural body");
}

int run(const po::variables_map& vm, CommandContext& context) {
  const int frames = vm["frames"].as<int>();
  const int vertices = vm["vertices"].as<int>();
  if (frames < 4 || frames > 10000) throw po::invalid_option_value("--frames (4 to 10000)");
  if (vertices < 500 || vertices > 15000) throw po::invalid_option_value("--vertices (500 to 15000)");
  const std::filesystem::path out = vm["out"].as<std::string>();
  std::filesystem::create_directories(out);
  std::ostream& o = context.out;

  geometry::DatasetPlanOptions plan;
  plan.body = "procedural:" + std::to_string(vertices);
  plan.train_identities = 3;
  plan.validation_identities = 1;
  plan.motions = {"walk", "jump"};
  plan.frames_per_motion = frames;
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
  return kSuccess;
}

}  // namespace

Command demo_command() {
  return {"demo", "run the main path on built-in defaults, with no data needed", describe, run,
          "[--out DIR] [--frames N]"};
}

}  // namespace tstn::cli
