// tstn demo: the whole path on built-in defaults, with no data on the machine. Today that path is
// the foundation: build a mesh, animate it, write the sequence, read it back and check it.
#include <cmath>
#include <filesystem>

#include "cli.h"
#include "command.h"
#include "tstn/error.h"
#include "tstn/eval/rmsd.h"
#include "tstn/geometry/bounding_box.h"
#include "tstn/geometry/mesh_io.h"
#include "tstn/geometry/primitives.h"
#include "tstn/geometry/sequence_io.h"
#include "tstn/geometry/topology_report.h"
#include "tstn/log.h"

namespace tstn::cli {
namespace {

void describe(po::options_description& options, po::positional_options_description&) {
  options.add_options()
      ("out", po::value<std::string>()->default_value("tstn-demo"), "folder for the demo's output")
      ("frames", po::value<int>()->default_value(30), "frames of the demo sequence")
      ("subdivisions", po::value<int>()->default_value(3), "icosphere subdivisions (0 to 6)");
}

// A squash-and-stretch bounce: volume-preserving scaling plus a vertical hop, one cycle.
geometry::MeshSequence bounce(const geometry::Mesh& rest, int frames) {
  geometry::MeshSequence seq;
  seq.F = rest.F;
  seq.fps = 30.0;
  for (int t = 0; t < frames; ++t) {
    const double phase = 2.0 * M_PI * t / frames;
    const double sy = 1.0 + 0.25 * std::cos(phase);
    const double sxz = 1.0 / std::sqrt(sy);
    geometry::Vertices V = rest.V;
    V.col(0) *= sxz;
    V.col(1) *= sy;
    V.col(2) *= sxz;
    V.col(1).array() += 0.5 * std::abs(std::sin(phase / 2.0));
    seq.push_back(std::move(V));
  }
  return seq;
}

int run(const po::variables_map& vm, CommandContext& context) {
  const int frames = vm["frames"].as<int>();
  const int subdivisions = vm["subdivisions"].as<int>();
  if (frames < 1 || frames > 10000) throw po::invalid_option_value("--frames (1 to 10000)");
  if (subdivisions < 0 || subdivisions > 6) throw po::invalid_option_value("--subdivisions (0 to 6)");
  const std::filesystem::path out = vm["out"].as<std::string>();
  std::filesystem::create_directories(out);

  const geometry::Mesh rest = geometry::make_icosphere(subdivisions, 0.5);
  const geometry::MeshSequence seq = bounce(rest, frames);
  const std::string folder = (out / "bounce").string();
  geometry::write_sequence(folder, seq);
  geometry::write_mesh(out / "rest.obj", rest);
  geometry::write_mesh(out / "rest.off", rest);

  const geometry::MeshSequence back = geometry::read_sequence(folder);
  const eval::SequenceRmsd error = eval::rmsd(seq, back);
  const geometry::TopologyReport topo = geometry::topology_report(back.F, back.num_vertices());
  const geometry::BoundingBox box = geometry::bounding_box(back);

  context.out << "tstn demo: built-in foundation demo (no data needed)\n"
              << "  mesh:        icosphere, " << rest.num_vertices() << " vertices, "
              << rest.num_faces() << " triangles, watertight: "
              << (topo.is_watertight() ? "yes" : "no") << "\n"
              << "  sequence:    " << back.num_frames() << " frames at " << back.fps
              << " fps, written to " << folder << "\n"
              << "  bounds:      " << box.extent()(0) << " x " << box.extent()(1) << " x "
              << box.extent()(2) << " m\n"
              << "  round trip:  RMSD " << error.mean << " m (max " << error.max << " m)\n";
  if (error.max != 0.0) {
    throw Error("the sequence read back differs from the one written", {folder});
  }
  return kSuccess;
}

}  // namespace

Command demo_command() {
  return {"demo", "run the main path on built-in defaults, with no data needed", describe, run,
          "[--out DIR]"};
}

}  // namespace tstn::cli
