#include "tstn/geometry/mesh/mesh_sequence.h"

#include <string>
#include <utility>

#include "tstn/geometry/core/error.h"

namespace tstn::geometry {

Mesh MeshSequence::frame(Eigen::Index t) const {
  if (t < 0 || t >= num_frames()) {
    throw InvalidInput("frame index " + std::to_string(t) + " is out of range; the sequence has " +
                       std::to_string(num_frames()) + " frames");
  }
  return Mesh{frames[static_cast<std::size_t>(t)], F};
}

void MeshSequence::push_back(Vertices V) {
  if (!frames.empty() && V.rows() != num_vertices()) {
    ErrorLocation where;
    where.frame = num_frames();
    throw InvalidInput("frame has " + std::to_string(V.rows()) + " vertices but frame 0 has " +
                           std::to_string(num_vertices()),
                       where, "every frame of a sequence must share one connectivity");
  }
  frames.push_back(std::move(V));
}

}  // namespace tstn::geometry
