// A motion sequence of meshes that share one connectivity: T frames of vertex positions over a single
// face array, at a frame rate. Every frame has the same vertex count (checked where frames are added
// or loaded, with an error that names the frame).
#pragma once

#include <vector>

#include "tstn/geometry/mesh/mesh.h"

namespace tstn::geometry {

struct MeshSequence {
  Faces F;                       // shared triangles
  std::vector<Vertices> frames;  // frames[t] is #V by 3, metres
  double fps = 30.0;             // frames per second

  Eigen::Index num_frames() const { return static_cast<Eigen::Index>(frames.size()); }
  // Vertex count of the frames; 0 for an empty sequence.
  Eigen::Index num_vertices() const { return frames.empty() ? 0 : frames.front().rows(); }
  // Copies frame t out as a stand-alone mesh. Throws tstn::InvalidInput when t is out of range.
  Mesh frame(Eigen::Index t) const;
  // Appends a frame after checking its vertex count against the first frame.
  // Throws tstn::InvalidInput, naming the frame, when it differs.
  void push_back(Vertices V);
};

}  // namespace tstn::geometry
