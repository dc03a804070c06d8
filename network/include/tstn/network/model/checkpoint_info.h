// A checkpoint's metadata: the architecture, the training position, the body it was trained on and
// a checksum of its tensors, as "key=value" text lines (readable, and it needs no JSON library or
// libtorch, so that it can be fuzzed on its own).
#pragma once

#include <cstdint>
#include <string>

#include "tstn/network/model/options.h"

namespace tstn::network {

// Schema 2's checksum covers the metadata, the faces and, in a training checkpoint, the
// discriminator and optimiser state; schema 1's covered the generator alone, and is still read.
// Schema 3 is schema 2 with given_source_rest, written only for such a model, so that a tstn that
// cannot honour the flag refuses the model by its schema instead of running it on the estimate
// it was not trained for (2.8 times further from the truth); every other checkpoint stays schema 2.
inline constexpr int kCheckpointSchema = 3;
inline constexpr int kGivenRestSchema = 3;
inline constexpr int kPlainCheckpointSchema = 2;
inline constexpr int kOldestCheckpointSchema = 1;

// Metadata stored with a checkpoint.
struct CheckpointInfo {
  int schema = kCheckpointSchema;
  NetworkOptions network;
  std::int64_t step = 0;          // optimiser steps taken
  int epoch = 0;                  // epochs completed
  std::uint64_t seed = 1;
  std::string body;               // as load_body_model takes it; empty when unknown
  int decimate = 0;
  // FNV-1a (hex) over the metadata without this line, the faces and the generator's tensors
  // (schema 2); over the generator's tensors alone in schema 1, where it may be missing. load_model
  // and Trainer::resume verify it.
  std::string checksum;
  // A training checkpoint's FNV-1a over the discriminator's tensors and both optimisers' state;
  // empty in an inference model. Trainer::resume verifies it.
  std::string training_checksum;
};

std::string encode_checkpoint_info(const CheckpointInfo& info);
// Throws tstn::ModelError naming `file` for text that is not tstn metadata, lacks a key, holds a
// malformed value, or describes an architecture out of range. A later schema comes back with only
// `schema` set, for the caller to refuse.
CheckpointInfo decode_checkpoint_info(const std::string& text, const std::string& file);

}  // namespace tstn::network
