// tstn body: writes a body model's mesh for a shape, to look at identities or feed other tools.
#include "cli.h"
#include "command.h"
#include "input.h"
#include "tstn/geometry/bodies/load_body_model.h"
#include "tstn/geometry/io/mesh_io.h"

namespace tstn::cli {
namespace {

void describe(po::options_description& options, po::positional_options_description&) {
  add_body_options(options);
  add_floor_option(options);
  options.add_options()
      ("out,o", po::value<std::string>(), "mesh file to write (.obj, .ply, .off)")
      ("list", "print the skeleton and the shape parameters");
}

int run(const po::variables_map& vm, CommandContext& context) {
  const auto body = body_from(vm);
  if (vm.count("list")) {
    context.out << body->name() << " body: " << body->num_vertices() << " vertices, "
                << body->faces().rows() << " triangles, " << body->skeleton().size() << " joints\n"
                << "shape parameters:";
    for (const auto& n : body->shape_parameter_names()) context.out << " " << n;
    context.out << "\njoints:";
    for (const auto& n : body->skeleton().names) context.out << " " << n;
    context.out << "\n";
  }
  if (vm.count("out")) {
    const Eigen::VectorXd beta = beta_from(vm["beta"].as<std::string>());
    const std::string out = vm["out"].as<std::string>();
    geometry::Mesh rest = body->rest_mesh(beta);
    rest.V.col(1).array() += floor_shift(vm, rest.V);
    geometry::write_mesh(out, rest);
    context.out << "wrote " << out << "\n";
  } else if (!vm.count("list")) {
    throw po::error("give --out FILE or --list");
  }
  return kSuccess;
}

}  // namespace

Command body_command() {
  return {"body", "write a body model's mesh for given shape parameters", describe, run,
          "[--body SPEC] [--beta B0,B1,...] --out FILE | --list"};
}

}  // namespace tstn::cli
