// Datasets of identities x motions (docs/design.md, Dataset). Every identity performs every motion of
// its split; the ground truth for (identity A moving in motion m, identity B) is B's sequence of m.
// On disk, a folder holds:
//   manifest.json         the DatasetSpec, the template size and a checksum of every file
//   faces.i32             #F x 3 int32, little-endian
//   rest/ID.f32           each identity's rest mesh, #V x 3 float32
//   seq/ID_MOTION.f32     T x #V x 3 float32, one file per identity and motion
// The whole folder regenerates bit for bit from the spec in its manifest.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "tstn/geometry/core/split.h"

namespace tstn::geometry {

struct IdentitySpec {
  std::string name;
  Split split = Split::kTrain;
  std::vector<double> beta;
};

struct MotionSpec {
  std::string name;
  Split split = Split::kTrain;
  std::string source;      // a procedural clip name or a .bvh path
  double speed = 1.0;      // procedural clips: tempo
  int first_frame = 0;     // frames skipped at the start (after resampling)
};

struct DatasetSpec {
  std::string body = "procedural";  // as load_body_model takes it
  int decimate = 0;                 // template vertices after decimation (0: none)
  std::vector<IdentitySpec> identities;
  std::vector<MotionSpec> motions;
  double fps = 30.0;
  int frames_per_motion = 60;       // frames kept of each motion
  bool dynamics = true;             // soft-tissue secondary motion
  std::uint64_t seed = 1;           // identities' shapes and the soft-tissue variation
};

struct DatasetPlanOptions {
  std::string body = "procedural";
  int decimate = 0;
  int train_identities = 18;        // the paper's split: 18 training and 9 validation identities
  int validation_identities = 9;
  // Procedural clip names, .bvh files or folders of them. Empty: the seven procedural clips.
  std::vector<std::string> motions;
  double fps = 30.0;
  int frames_per_motion = 60;
  double skip_seconds = 0.0;        // mocap: skip this much at the start of each file
  bool dynamics = true;
  std::uint64_t seed = 1;
};

// Draws identities and splits the motions:
//  - shapes are drawn from the seed within each body's plausible range;
//  - procedural clips: every clip is a training motion at tempo 1, and a validation motion at
//    tempo 1.2 starting half a second in, so that no validation frame is a training frame;
//  - mocap files, sorted by name: every third (the 2nd, 5th, ...) is a validation motion.
// Throws tstn::InvalidInput for an empty motion list or a folder without .bvh files.
DatasetSpec plan_dataset(const DatasetPlanOptions& options);

struct DatasetProgress {
  std::size_t done = 0;   // sequences written
  std::size_t total = 0;
  std::string current;    // the sequence being written
};
using ProgressCallback = std::function<void(const DatasetProgress&)>;

// Generates the dataset into `folder`, which must not exist (or, with `replace`, is replaced only
// once the new one is complete). Writes into a temporary sibling folder and renames it at the end,
// so an error or interruption leaves no partial dataset. Throws what the body, motions and I/O
// throw.
void generate_dataset(const DatasetSpec& spec, const std::filesystem::path& folder,
                      const ProgressCallback& progress = {}, bool replace = false);

// Reads the spec back from a dataset folder's manifest.json (or the manifest file itself).
// Throws tstn::IoError for a missing file and tstn::InvalidInput, naming the key, for a malformed
// one.
DatasetSpec read_dataset_spec(const std::filesystem::path& folder_or_manifest);
// The same from a manifest's text; `file` names it in messages.
DatasetSpec parse_dataset_spec(const std::string& text, const std::string& file);

}  // namespace tstn::geometry
