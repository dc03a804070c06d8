// tstn info: counts, bounds and topology of a mesh or a sequence.
#include <iomanip>

#include <nlohmann/json.hpp>

#include "cli.h"
#include "command.h"
#include "input.h"
#include "tstn/geometry/mesh/bounding_box.h"
#include "tstn/geometry/mesh/topology_report.h"

namespace tstn::cli {
namespace {

void describe(po::options_description& options, po::positional_options_description& positional) {
  options.add_options()
      ("input", po::value<std::string>()->required(),
       "a mesh (.obj, .ply, .off) or a sequence: a folder, a pattern such as frame_%04d.obj, or a "
       ".txt list")
      ("group", po::value<std::string>()->default_value(""),
       "OBJ only: describe just the faces of this group, e.g. body")
      ("fps", po::value<double>()->default_value(30.0), "frame rate of a sequence that states none")
      ("json", "print one JSON object instead of text");
  positional.add("input", 1);
}

std::string vec3(const Eigen::RowVector3d& v) {
  std::ostringstream os;
  os << std::setprecision(6) << v(0) << " " << v(1) << " " << v(2);
  return os.str();
}

const char* yes_no(bool b) { return b ? "yes" : "no"; }

// What `info` reports of a mesh or sequence.
struct Facts {
  const LoadedInput& in;
  const std::string& group;
  geometry::TopologyReport topo;
  geometry::BoundingBox box;
};

nlohmann::ordered_json facts_json(const Facts& f) {
  const LoadedInput& in = f.in;
  const std::string& group = f.group;
  const geometry::TopologyReport& topo = f.topo;
  const geometry::BoundingBox& box = f.box;
  nlohmann::ordered_json j;
  j["source"] = in.source;
  j["kind"] = in.mesh ? "mesh" : "sequence";
  if (!group.empty()) j["group"] = group;
  if (in.sequence) {
    j["frames"] = in.sequence->sequence.num_frames();
    j["fps"] = in.sequence->sequence.fps;
  }
  j["vertices"] = topo.vertices;
  j["unreferenced_vertices"] = topo.unreferenced_vertices;
  j["faces"] = topo.faces;
  j["edges"] = topo.edges;
  j["bounding_box"] = {{"min", {box.min(0), box.min(1), box.min(2)}},
                       {"max", {box.max(0), box.max(1), box.max(2)}},
                       {"diagonal", box.diagonal()}};
  j["manifold"] = topo.is_manifold();
  j["closed"] = topo.is_closed();
  j["watertight"] = topo.is_watertight();
  j["boundary_edges"] = topo.boundary_edges;
  j["nonmanifold_edges"] = topo.nonmanifold_edges;
  j["nonmanifold_vertices"] = topo.nonmanifold_vertices;
  j["misoriented_edges"] = topo.misoriented_edges;
  j["degenerate_faces"] = topo.degenerate_faces;
  j["components"] = topo.components;
  j["euler_characteristic"] = topo.euler_characteristic;
  if (in.mesh) {
    j["file_vertices"] = in.mesh->file_vertices;
    j["polygons_triangulated"] = in.mesh->polygons_split;
    j["groups"] = in.mesh->groups.size();
  }
  return j;
}

void print_facts(const Facts& f, std::ostream& out) {
  const LoadedInput& in = f.in;
  const std::string& group = f.group;
  const geometry::TopologyReport& topo = f.topo;
  const geometry::BoundingBox& box = f.box;
  out << "source:      " << in.source << (in.mesh ? " (mesh)" : " (sequence)") << "\n";
  if (!group.empty()) {
    out << "group:       " << group;
    if (in.mesh) out << " (" << in.mesh->file_vertices << " vertices in the file)";
    out << "\n";
  }
  if (in.sequence) {
    out << "frames:      " << in.sequence->sequence.num_frames() << " at "
        << in.sequence->sequence.fps << " fps\n";
  }
  out << "vertices:    " << topo.vertices;
  if (topo.unreferenced_vertices) out << " (" << topo.unreferenced_vertices << " in no face)";
  out << "\nfaces:       " << topo.faces << " triangles";
  if (in.mesh && in.mesh->polygons_split) {
    out << " (" << in.mesh->polygons_split << " polygons triangulated)";
  }
  out << "\nedges:       " << topo.edges << "\n";
  if (in.mesh && !in.mesh->groups.empty()) out << "groups:      " << in.mesh->groups.size() << "\n";
  out << "bbox min:    " << vec3(box.min) << "\n"
      << "bbox max:    " << vec3(box.max) << "\n"
      << "bbox size:   " << vec3(box.extent()) << "\n"
      << "manifold:    " << yes_no(topo.is_manifold());
  if (!topo.is_manifold()) {
    out << " (" << topo.nonmanifold_edges << " non-manifold edges, " << topo.nonmanifold_vertices
        << " non-manifold vertices, " << topo.degenerate_faces << " degenerate faces)";
  }
  out << "\nwatertight:  " << yes_no(topo.is_watertight());
  if (!topo.is_watertight()) {
    out << " (" << topo.boundary_edges << " boundary edges, " << topo.misoriented_edges
        << " misoriented edges)";
  }
  out << "\ncomponents:  " << topo.components << "\n"
      << "euler char.: " << topo.euler_characteristic << "\n";
}

int run(const po::variables_map& vm, CommandContext& context) {
  geometry::SequenceReadOptions options;
  options.fps = vm["fps"].as<double>();
  options.mesh.group = vm["group"].as<std::string>();
  const LoadedInput in = load_input(vm["input"].as<std::string>(), options);
  const Eigen::Index num_vertices =
      in.mesh ? in.mesh->mesh.num_vertices() : in.sequence->sequence.num_vertices();
  const Facts facts{in, options.mesh.group, geometry::topology_report(in.faces(), num_vertices),
                    in.mesh ? geometry::bounding_box(in.mesh->mesh.V) : geometry::bounding_box(in.sequence->sequence)};
  if (vm.count("json")) {
    context.out << facts_json(facts).dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";  // file names may not be UTF-8
  } else {
    print_facts(facts, context.out);
  }
  return kSuccess;
}

}  // namespace

Command info_command() {
  return {"info", "print counts, bounding box, manifoldness and watertightness", describe, run,
          "<mesh-or-sequence> [--group NAME] [--json]"};
}

}  // namespace tstn::cli
