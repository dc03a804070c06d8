// Datasets of identities x motions (docs/design.md, "Data flow"). Every identity performs every motion of
// its split, or of a motion with listed performers only those identities do; the ground truth for
// (identity A moving in motion m, identity B) is B's sequence of m, for two performers of m.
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

#include "tstn/geometry/bodies/load_body_model.h"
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
  std::string source;      // a procedural clip name, random:SEED, or a .bvh or .npz path
  double speed = 1.0;      // procedural clips: tempo
  int first_frame = 0;     // frames skipped at the start (after resampling)
  // The identities that perform it, by name; empty: every identity of its split.
  std::vector<std::string> performers;
  // BVH: keep a leading reference pose (MotionSourceOptions::keep_reference_frame). A manifest
  // written before the option existed reads as true, which is what its frames were made with.
  bool keep_reference_frame = false;
};

// Whether `identity` performs `motion`: the same split, and among its performers when it lists them.
bool performs(const IdentitySpec& identity, const MotionSpec& motion);

struct DatasetSpec {
  std::string body = kDefaultBody;  // as load_body_model takes it
  int decimate = 0;                 // template vertices after decimation (0: none)
  std::vector<IdentitySpec> identities;
  std::vector<MotionSpec> motions;
  double fps = 30.0;
  int frames_per_motion = 60;       // frames kept of each motion (0: whole mocap files)
  bool dynamics = true;             // soft-tissue secondary motion
  std::uint64_t seed = 1;           // identities' shapes and the soft-tissue variation
};

struct DatasetPlanOptions {
  std::string body = kDefaultBody;
  int decimate = 0;
  int train_identities = 18;        // the paper's split: 18 training and 9 validation identities
  int validation_identities = 9;
  // Procedural clip names, random:SEED, .bvh or AMASS .npz files, or folders of .bvh files. Empty:
  // the seven procedural clips.
  std::vector<std::string> motions;
  double fps = 30.0;
  int frames_per_motion = 60;       // 0: whole mocap files
  double skip_seconds = 0.0;        // mocap: skip this much at the start of each file
  bool keep_reference_frame = false;  // BVH: keep a leading reference pose (MotionSpec)
  bool dynamics = true;
  std::uint64_t seed = 1;
  // Mocap named SUBJECT_TRIAL.bvh (CMU: 01_01.bvh, 001_01.bvh): the subjects whose files are
  // validation motions; the others are training motions, and a (subject, trial) met twice counts
  // once. Empty: every third file is a validation motion.
  std::vector<int> validation_subjects;
  // Performers per motion, taken in turn from the split's identities (0: all of them), to bound
  // the disk a dataset of many long motions takes.
  int performers_per_motion = 0;
};

// Draws identities and splits the motions:
//  - shapes are drawn from the seed within each body's plausible range;
//  - procedural clips: every clip is a training motion at tempo 1, and a validation motion at
//    tempo 1.2 starting half a second in, so that no validation frame is a training frame;
//  - random motions, in the order given: every third (the 2nd, 5th, ...) is a validation motion,
//    or, with validation_subjects, every one is a training motion (Val is those subjects' mocap);
//  - mocap files, sorted by path: every third (the 2nd, 5th, ...) is a validation motion, or with
//    validation_subjects those of the listed subjects;
//  - with performers_per_motion, motion k of a split is performed by identities k*P to k*P+P-1
//    of that split, modulo their number.
// Throws tstn::InvalidInput for an empty motion list, a folder without .bvh files, or a file name
// without its subject when subjects split the motions.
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
