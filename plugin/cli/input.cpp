#include "input.h"

#include "tstn/geometry/bodies/load_body_model.h"

namespace tstn::cli {

LoadedInput load_input(const std::string& source, const geometry::SequenceReadOptions& options) {
  LoadedInput in;
  in.source = source;
  if (geometry::is_sequence_source(source)) {
    in.sequence = geometry::read_sequence_file(source, options);
  } else {
    in.mesh = geometry::read_mesh_file(source, options.mesh);
  }
  return in;
}

void add_body_options(boost::program_options::options_description& options) {
  namespace po = boost::program_options;
  options.add_options()
      ("body", po::value<std::string>()->default_value("procedural"),
       "procedural[:VERTICES], makehuman:FOLDER or smpl:FILE.npz")
      ("decimate", po::value<int>()->default_value(0),
       "decimate the body's template to this many vertices, with exact correspondence (0: no)")
      ("beta", po::value<std::string>()->default_value(""),
       "comma-separated shape parameters (missing ones are 0, the mean shape)");
}

geometry::BodyModel::Ptr body_from(const boost::program_options::variables_map& vm) {
  return geometry::load_body_model(vm["body"].as<std::string>(), vm["decimate"].as<int>());
}

Eigen::VectorXd beta_from(const std::string& text) {
  return text.empty() ? Eigen::VectorXd() : geometry::parse_beta(text);
}

}  // namespace tstn::cli
