// Loading a command's mesh-or-sequence argument the same way in every command.
#pragma once

#include <optional>
#include <string>

#include "tstn/geometry/mesh_io.h"
#include "tstn/geometry/sequence_io.h"

namespace tstn::cli {

struct LoadedInput {
  std::string source;
  std::optional<geometry::MeshFile> mesh;          // set for a single mesh file
  std::optional<geometry::SequenceFile> sequence;  // set for a folder, pattern or list

  const geometry::Faces& faces() const { return mesh ? mesh->mesh.F : sequence->sequence.F; }
};

// A folder, a frame pattern or a list file is read as a sequence; a .obj/.ply/.off file as a mesh.
LoadedInput load_input(const std::string& source, const geometry::SequenceReadOptions& options);

}  // namespace tstn::cli
