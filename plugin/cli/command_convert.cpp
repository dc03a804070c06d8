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
      ("input", po::value<std::string>()->required(), "mesh file or sequence (folder, pattern, .txt list, .npz)")
      ("output", po::value<std::string>()->required(),
       "mesh file, or for a sequence input a folder, a pattern such as out/frame_%04d.obj, a .txt "
       "list, an .npz (numpy) or a .glb (glTF, animated)")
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

  const auto kind = geometry::sequence_source_kind(output);
  const bool archive = kind == geometry::SequenceSourceKind::kNpz || kind == geometry::SequenceSourceKind::kGlb;
  if (in.mesh && !archive) {
    if (geometry::is_sequence_source(output)) {
      throw InvalidInput("the input is one mesh but the output '" + output + "' names a sequence", {},
                         "give an output file ending in .obj, .ply, .off, .stl, .npz or .glb");
    }
    geometry::write_mesh(output, in.mesh->mesh, write);
    context.out << "wrote " << output << " (" << in.mesh->mesh.num_vertices() << " vertices, "
                << in.mesh->mesh.num_faces() << " triangles)\n";
    return kSuccess;
  }
  if (in.mesh) {  // one mesh as a sequence of one frame
    geometry::MeshSequence one;
    one.F = in.mesh->mesh.F;
    one.frames = {in.mesh->mesh.V};
    one.fps = read.fps;
    geometry::write_sequence(output, one);
    context.out << "wrote " << output << " (" << one.num_vertices() << " vertices, " << one.F.rows() << " triangles)\n";
    return kSuccess;
  }
  if (!geometry::is_sequence_source(output)) {
    throw InvalidInput("the input is a sequence but the output '" + output + "' names one mesh",
                       {}, "give a folder, a frame pattern, a .txt list, an .npz or a .glb as the output");
  }
  geometry::SequenceWriteOptions options;
  options.frame_pattern = vm["frame-pattern"].as<std::string>();
  options.mesh = write;
  geometry::write_sequence(output, in.sequence->sequence, options);
  context.out << "wrote " << in.sequence->sequence.num_frames() << " frames to " << output << "\n";
  return kSuccess;
}

}  // namespace

Command convert_command() {
  return {"convert", "convert a mesh or a sequence between OBJ, PLY, OFF, STL, NPZ and glTF (.glb, written only)", describe, run,
          "<input> <output> [--ply binary|ascii] [--group NAME]"};
}

}  // namespace tstn::cli
