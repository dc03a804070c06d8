// The architecture options of the Temporal Shape Transfer Network (docs/design.md, Network). They are
// part of every checkpoint: a model is only ever loaded into the architecture it was trained with.
#pragma once

#include <string>

namespace tstn::network {

enum class Temporal { kGlobal, kPointwise, kNone };
enum class PosePool { kNone, kMax };
enum class DecoderKind { kSpadain, kMlp };
enum class OutputKind { kAbsolute, kDisplacement, kSkinned };

struct NetworkOptions {
  int num_vertices = 0;          // N of the template; the global temporal encoder and D's MLP need it
  int window = 4;                // T, consecutive frames per window, 1 to 8
  int width = 1024;              // E_s output channels, the decoder's bottleneck (1024 in the paper)
  Temporal temporal = Temporal::kGlobal;
  PosePool pose_pool = PosePool::kNone;
  int global_hidden = 1024;      // E_t global: Linear(3N -> this)
  int lstm_hidden = 256;         // E_t global: LSTM hidden size
  int lstm_layers = 3;           // E_t global: LSTM layers
  int pointwise_hidden = 32;     // E_t pointwise: per-vertex LSTM size
  bool pooled_discriminator = false;  // D as a vertex-count-independent pooled network
  // Beyond the paper (its configuration is the default of each):
  // the decoder also takes the identity's own per-vertex features (E_s on the identity), the
  // max-pooled global codes of the pose frame and of the identity, and the pose frame's raw
  // coordinates, the inputs of a plain PointNet-style yardstick that generalises to new bodies;
  bool global_codes = false;
  // the decoder: the paper's SPAdaIN blocks, as wide as their input C (so they widen with the
  // global codes), or a pointwise MLP C -> W -> W/2 -> W/4 -> 3 (ReLU);
  DecoderKind decoder = DecoderKind::kSpadain;
  // the output: absolute coordinates, a displacement added to the pose frame, or skinned: the
  // identity's own rest posed by linear blend skinning with a rotation per joint that a pose head
  // predicts for each frame (6D, over the window through an LSTM unless temporal=none), plus the
  // decoder's per-vertex residual bounded by residual_bound (tstn/network/model/skinning.h). A
  // skinned generator holds its body's rig (skinning_rig.h) and needs the identity at rest.
  OutputKind output = OutputKind::kAbsolute;
  int num_joints = 0;            // skinned: the rig's joint count
  double residual_bound = 0.03;  // skinned: the largest residual per coordinate, metres
  // skinned: start each frame's rotations from the per-part Kabsch estimate of the pose frame
  // against the template's rest (part_rotations), the head predicting a correction; else from
  // the identity rotation.
  bool pose_estimate = true;
  // skinned: carry the source's own motion. Each frame's rest shape is estimated from the frame (the
  // shape of the rig's basis whose rigid pair distances are the frame's: source_rest.h), and the
  // output is the pose frame plus the identity's rest posed by the head's rotations minus that
  // estimate posed by the same rotations, plus the residual: an error in a rotation moves the output
  // only by what the two shapes differ, and the source's soft tissue and timing come through as
  // they are.
  bool carry_source = false;
  int shape_components = 0;      // carry_source: the rig's shape basis columns
  // carry_source: trained on the source's true rest (Example::source_rest) instead of its pair-
  // distance estimate, and given it at inference wherever it is known (InferenceOptions::
  // given_source_rest); elsewhere its estimate is refined through the skinning
  // (refine_rest_by_skinning). A model trained on the pair-distance estimate learns to make up
  // for that estimate's bias, and does worse when handed the true rest.
  bool given_source_rest = false;

  // Throws tstn::InvalidInput saying which option is out of range or which combination cannot work.
  void validate() const;
  // The decoder's input channels: width + 3 (E_t, unless none) + 3 (identity xyz), and with
  // global_codes 3 width + 3 more (identity features, both global codes, pose xyz).
  int decoder_channels() const;
  // Whether the options are the paper's architecture (none of the options beyond it).
  bool paper_decoder() const {
    return !global_codes && decoder == DecoderKind::kSpadain && output == OutputKind::kAbsolute;
  }
};

// The single-frame NPT-style baseline: T = 1 and no temporal encoder.
NetworkOptions single_frame_options(int num_vertices, int width);

Temporal parse_temporal(const std::string& name);
std::string to_string(Temporal temporal);
PosePool parse_pose_pool(const std::string& name);
std::string to_string(PosePool pool);
DecoderKind parse_decoder(const std::string& name);  // spadain, mlp
std::string to_string(DecoderKind decoder);
OutputKind parse_output(const std::string& name);    // absolute, displacement, skinned
std::string to_string(OutputKind output);

}  // namespace tstn::network
