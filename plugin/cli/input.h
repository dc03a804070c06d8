// Loading a command's mesh-or-sequence argument the same way in every command.
#pragma once

#include <optional>
#include <string>

#include <boost/program_options.hpp>

#include "tstn/geometry/bodies/body_model.h"
#include "tstn/geometry/io/mesh_io.h"
#include "tstn/geometry/io/sequence_io.h"

namespace tstn::cli {

struct LoadedInput {
  std::string source;
  std::optional<geometry::MeshFile> mesh;          // set for a single mesh file
  std::optional<geometry::SequenceFile> sequence;  // set for a folder, pattern or list

  const geometry::Faces& faces() const { return mesh ? mesh->mesh.F : sequence->sequence.F; }
};

// A folder, a frame pattern or a list file is read as a sequence; a .obj/.ply/.off file as a mesh.
LoadedInput load_input(const std::string& source, const geometry::SequenceReadOptions& options);

// --body, --decimate and --beta, as the commands that build a body share them.
void add_body_options(boost::program_options::options_description& options);
geometry::BodyModel::Ptr body_from(const boost::program_options::variables_map& vm);
// "B0,B1,..." to beta; an empty text is the mean shape.
Eigen::VectorXd beta_from(const std::string& text);

}  // namespace tstn::cli
