// Reading a dataset folder written by generate_dataset without loading it into memory: sequence
// files are memory-mapped, and windows of T consecutive frames are handed out as views.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "tstn/geometry/dataset/dataset.h"
#include "tstn/geometry/mesh/mesh.h"
#include "tstn/geometry/mesh/mesh_sequence.h"

namespace tstn::geometry {

// One training or validation example: identity `target` takes the motion of identity `source`
// over frames [first_frame, first_frame + T) of `motion`; the identity is shown in frame
// `identity_frame` of `identity_motion` (or at rest when identity_motion < 0).
struct WindowIndex {
  int source = 0;
  int target = 0;
  int motion = 0;
  int first_frame = 0;
  int identity_motion = -1;
  int identity_frame = 0;
};

struct WindowOptions {
  int length = 4;              // T, consecutive frames
  int stride = 1;              // between window starts
  bool rest_identity = false;  // show the identity at rest instead of in another frame's pose
  std::uint64_t seed = 1;      // picks each window's identity pose
  bool include_same = false;   // also pairs of an identity with itself
};

class DatasetReader {
 public:
  // Opens the folder and checks every file's size against the manifest. Throws tstn::IoError for
  // a missing file and tstn::ModelError for a size that does not match (naming the file).
  explicit DatasetReader(const std::filesystem::path& folder);
  ~DatasetReader();
  DatasetReader(const DatasetReader&) = delete;
  DatasetReader& operator=(const DatasetReader&) = delete;

  const DatasetSpec& spec() const;
  Eigen::Index num_vertices() const;
  const Faces& faces() const;
  int num_identities() const;
  int num_motions() const;
  int num_frames(int motion) const;
  std::vector<int> identities(Split split) const;
  std::vector<int> motions(Split split) const;
  // The identities that perform motion m, in index order.
  const std::vector<int>& performers(int motion) const;

  // T x #V x 3 floats of identity i in motion m, starting at frame t, straight from the mapping.
  // Throws tstn::InvalidInput when the range is outside the sequence.
  const float* frames(int identity, int motion, int first_frame, int count) const;
  const float* rest(int identity) const;
  // Copies, for tools and tests.
  MeshSequence sequence(int identity, int motion) const;
  Mesh rest_mesh(int identity) const;

  // Every window of the split: pairs of (source, target) identities that both perform a motion of
  // the split, starts every `stride` frames. Deterministic for the options.
  std::vector<WindowIndex> windows(Split split, const WindowOptions& options = {}) const;

  // Recomputes every file's checksum; throws tstn::ModelError naming the first file that differs.
  void verify() const;

 private:
  struct Data;
  std::unique_ptr<Data> data_;
};

}  // namespace tstn::geometry
