// The architecture options of the Temporal Shape Transfer Network (docs/design.md, Network). They are
// part of every checkpoint: a model is only ever loaded into the architecture it was trained with.
#pragma once

#include <string>

namespace tstn::network {

enum class Temporal { kGlobal, kPointwise, kNone };
enum class PosePool { kNone, kMax };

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

  // Throws tstn::InvalidInput saying which option is out of range or which combination cannot work.
  void validate() const;
  // The decoder's input channels: width + 3 (E_t, unless none) + 3 (identity xyz).
  int decoder_channels() const;
};

// The single-frame NPT-style baseline: T = 1 and no temporal encoder.
NetworkOptions single_frame_options(int num_vertices, int width);

Temporal parse_temporal(const std::string& name);
std::string to_string(Temporal temporal);
PosePool parse_pose_pool(const std::string& name);
std::string to_string(PosePool pool);

}  // namespace tstn::network
