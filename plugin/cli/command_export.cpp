// tstn export: one sequence (or rest mesh) of a dataset as mesh files.
#include "cli.h"
#include "command.h"
#include "tstn/geometry/core/error.h"
#include "tstn/geometry/dataset/dataset_reader.h"
#include "tstn/geometry/io/mesh_io.h"
#include "tstn/geometry/io/sequence_io.h"

namespace tstn::cli {
namespace {

void describe(po::options_description& options, po::positional_options_description& positional) {
  options.add_options()
      ("dataset", po::value<std::string>()->required(), "dataset folder")
      ("identity", po::value<std::string>(), "identity name (e.g. train00); --list shows them")
      ("motion", po::value<std::string>(), "motion name; leave out to export the identity's rest mesh")
      ("out,o", po::value<std::string>(), "a folder, frame pattern, .txt list, .npz or .glb; a mesh file for a rest mesh")
      ("frame-pattern", po::value<std::string>()->default_value("frame_%04d.ply"), "frame file names in a folder")
      ("list", "list the identities and motions");
  positional.add("dataset", 1);
}

int find_named(const std::vector<std::string>& names, const std::string& name, const char* what) {
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return static_cast<int>(i);
  }
  std::string known;
  for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
  throw InvalidInput(std::string("no ") + what + " '" + name + "'", {}, "the dataset has: " + known);
}

int run(const po::variables_map& vm, CommandContext& context) {
  const geometry::DatasetReader reader(vm["dataset"].as<std::string>());
  std::vector<std::string> ids, motions;
  for (const auto& i : reader.spec().identities) ids.push_back(i.name);
  for (const auto& m : reader.spec().motions) motions.push_back(m.name);
  if (vm.count("list")) {
    for (const auto& i : reader.spec().identities) context.out << "identity " << i.name << " (" << geometry::split_name(i.split) << ")\n";
    for (std::size_t m = 0; m < motions.size(); ++m) {
      context.out << "motion " << motions[m] << " (" << geometry::split_name(reader.spec().motions[m].split) << ", "
                  << reader.num_frames(static_cast<int>(m)) << " frames, " << reader.spec().motions[m].source << ")\n";
    }
    return kSuccess;
  }
  if (!vm.count("identity") || !vm.count("out")) throw po::error("give --identity and --out, or --list");
  const int i = find_named(ids, vm["identity"].as<std::string>(), "identity");
  const std::string out = vm["out"].as<std::string>();
  if (!vm.count("motion")) {
    geometry::write_mesh(out, reader.rest_mesh(i));
    context.out << "wrote " << out << "\n";
    return kSuccess;
  }
  const int m = find_named(motions, vm["motion"].as<std::string>(), "motion");
  geometry::SequenceWriteOptions write;
  write.frame_pattern = vm["frame-pattern"].as<std::string>();
  const geometry::MeshSequence sequence = reader.sequence(i, m);
  geometry::write_sequence(out, sequence, write);
  context.out << "wrote " << sequence.num_frames() << " frames to " << out << "\n";
  return kSuccess;
}

}  // namespace

Command export_command() {
  return {"export", "write a dataset's sequence or rest mesh as mesh files", describe, run,
          "<dataset> --identity NAME [--motion NAME] --out TARGET | --list"};
}

}  // namespace tstn::cli
