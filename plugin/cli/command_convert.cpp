// tstn convert: any supported mesh or sequence format to any other.
#include "cli.h"
#include "command.h"
#include "input.h"
#include "tstn/geometry/core/error.h"
#include "tstn/geometry/core/log.h"

namespace tstn::cli {
namespace {

void describe(po::options_description& options, po::positional_options_description& positional) {
  options.add_options()
      ("input", po::value<std::string>()->required(), "mesh file or sequence (folder, pattern, list)")
      ("output", po::value<std::string>()->required(),
       "mesh file, or for a sequence input a folder, a pattern such as out/frame_%04d.obj, or a "
       ".txt list")
      ("group", po::value<std::string>()->default_value(""), "OBJ only: keep just this group")
      ("ply", po::value<std::string>()->default_value("binary"), "PLY encoding: binary or ascii")
      ("frame-pattern", po::value<std::string>()->default_value("frame_%04d.ply"),
       "frame file names for folder and list outputs; the extension picks the format")
      ("fps", po::value<double>()->default_value(30.0), "frame rate of a sequence that states none");
  positional.add("input", 1).add("output", 1);
}

int run(const po::variables_map& vm, CommandContext& context) {
  geometry::MeshWriteOptions write;
  const std::string ply = vm["ply"].as<std::string>();
  if (ply == "ascii") write.ply_encoding = geometry::PlyEncoding::kAscii;
  else if (ply == "binary") write.ply_encoding = geometry::PlyEncoding::kBinary;
  else throw po::invalid_option_value("--ply " + ply + " (use binary or ascii)");

  geometry::SequenceReadOptions read;
  read.fps = vm["fps"].as<double>();
  read.mesh.group = vm["group"].as<std::string>();
  const std::string output = vm["output"].as<std::string>();
  const LoadedInput in = load_input(vm["input"].as<std::string>(), read);

  if (in.mesh) {
    if (geometry::is_sequence_source(output)) {
      throw InvalidInput("the input is one mesh but the output '" + output +
                             "' names a sequence", {}, "give an output file ending in .obj, .ply or .off");
    }
    geometry::write_mesh(output, in.mesh->mesh, write);
    context.out << "wrote " << output << " (" << in.mesh->mesh.num_vertices() << " vertices, "
                << in.mesh->mesh.num_faces() << " triangles)\n";
    return kSuccess;
  }
  if (!geometry::is_sequence_source(output)) {
    throw InvalidInput("the input is a sequence but the output '" + output + "' names one mesh",
                       {}, "give a folder, a frame pattern or a .txt list as the output");
  }
  geometry::SequenceWriteOptions options;
  options.frame_pattern = vm["frame-pattern"].as<std::string>();
  options.mesh = write;
  const auto paths = geometry::write_sequence(output, in.sequence->sequence, options);
  context.out << "wrote " << paths.size() << " frames to " << output << "\n";
  return kSuccess;
}

}  // namespace

Command convert_command() {
  return {"convert", "convert a mesh or a sequence between OBJ, PLY and OFF", describe, run,
          "<input> <output> [--ply binary|ascii] [--group NAME]"};
}

}  // namespace tstn::cli
