// Inference over sequences of any length (docs/design.md, Inference): T-frame windows with overlap,
// blended with weights that fall smoothly to the window's ends so that there is no seam between
// windows; the root translation (each frame's vertex centroid) is removed before the network and
// the source's restored after (for a carry_source model with one rest for the motion, moved as
// deformation transfer moves it: InferenceOptions::given_source_rest); the identity may be in any pose.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>

#include "tstn/geometry/mesh/mesh.h"
#include "tstn/geometry/mesh/mesh_sequence.h"
#include "tstn/network/model/modules.h"

namespace tstn::network {

// How a carry_source generator (options.h) estimates the source's own rest: once for the whole
// motion, from frames spread over it (one body performs it), or from each frame alone, as in
// training.
enum class SourceRestEstimate { kSequence, kFrame };

struct InferenceOptions {
  int stride = 0;            // frames between window starts; 0: half the window (at least 1)
  // Windows evaluated together; 0: one on the CPU, and on a GPU as many as keep the decoder's
  // widest activation within kBatchActivationBudget floats (at most 16). On this project's 2-core
  // machine a batch of 8 ran slower a window than one at a time at N 2000 (width 128 and 1024) and
  // at N 6890, width 1024 (tstn bench network; docs/performance.md), and held 8.0 GiB there.
  int windows_per_batch = 0;
  std::string device = "cpu";
  // Beyond the paper: the network's correction (its output minus the pose frame) low-passed over
  // time by a Gaussian of this many frames' standard deviation, cut at 3 sigma and renormalised at
  // the sequence's ends; 0 leaves it as predicted. The pose's own motion passes unfiltered, so a
  // fast limb does not lag; what is removed is the correction's frame-to-frame jitter. Needs the
  // identity to have the motion's vertex count (the correction is per vertex).
  double smoothing = 0.0;
  SourceRestEstimate source_rest = SourceRestEstimate::kSequence;  // ignored unless carry_source
  // carry_source: the source's own rest, #V by 3 in the motion's vertex order, in the identity's
  // frame, used instead of any estimate; empty: estimated as source_rest says. What deformation
  // transfer is given, where it is known (a dataset's source rest, a motion posed by tstn itself).
  // This rest, or the one estimate for the motion (kSequence, in the template's frame), also places
  // the result as deformation transfer does: each frame's centroid is the source's plus the
  // identity's rest centroid minus the source rest's. Each frame's own estimate (kFrame) leaves
  // the source's centroid.
  geometry::Vertices given_source_rest;
  // Called after each batch of windows with the windows done and their number (may be empty).
  std::function<void(std::size_t done, std::size_t total)> progress;
};

// The smoothing (InferenceOptions::smoothing) a transfer takes when none is asked for. 2 frames for
// a model that sees the source frame by frame: chosen on the training split of the cpu data
// (docs/results.md), it lowered the velocity error and the RMSD of every such model measured there.
// 0 for a carry_source model given one rest estimate for the whole motion (kSequence): it is smooth
// already, and smoothing raised its velocity error on Val (0.46 to 0.58 mm/frame, docs/results.md).
constexpr double kFrameModelSmoothing = 2.0;
double default_smoothing(const NetworkOptions& network, SourceRestEstimate source_rest);

// The correction `out - pose` (both [F, N, 3]) low-passed over frames as InferenceOptions::smoothing
// describes, added back to `pose`. Throws tstn::InvalidInput for a negative or non-finite sigma.
torch::Tensor smooth_correction(const torch::Tensor& out, const torch::Tensor& pose, double sigma);

// The automatic batch on a GPU: 32 Mi floats (128 MiB) for the widest activation.
constexpr std::int64_t kBatchActivationBudget = std::int64_t{1} << 25;
// The windows a batch takes under `options` for a generator of these options on Nid vertices.
int windows_per_batch(const NetworkOptions& network, std::int64_t identity_vertices, const InferenceOptions& options);

// identity  #V_id by 3, motion T frames of #V. Throws tstn::InvalidInput when the motion's vertex
// count differs from the model's template (both counts in the message), when the identity's
// differs and the model cannot take another topology, or when `faces` (if given) differ from the
// motion's.
geometry::MeshSequence transfer_sequence(Generator generator, const geometry::Vertices& identity,
                                         const geometry::MeshSequence& motion, const InferenceOptions& options = {},
                                         const geometry::Faces* template_faces = nullptr);

}  // namespace tstn::network
