#include "input.h"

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

}  // namespace tstn::cli
