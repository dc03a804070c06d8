// A checkpoint's metadata: the architecture, the training position, the body it was trained on and
// a checksum of its tensors, as "key=value" text lines (readable, and it needs no JSON library or
// libtorch, so that it can be fuzzed on its own).
#pragma once

#include <cstdint>
#include <string>

#include "tstn/network/model/options.h"

namespace tstn::network {

inline constexpr int kCheckpointSchema = 1;

// Metadata stored with a checkpoint.
struct CheckpointInfo {
  int schema = 1;
  NetworkOptions network;
  std::int64_t step = 0;          // optimiser steps taken
  int epoch = 0;                  // epochs completed
  std::uint64_t seed = 1;
  std::string body;               // as load_body_model takes it; empty when unknown
  int decimate = 0;
  // FNV-1a over the bytes of the saved module tensors (hex); empty in checkpoints written before
  // tstn kept one. load_model and Trainer::resume verify it.
  std::string checksum;
};

std::string encode_checkpoint_info(const CheckpointInfo& info);
// Throws tstn::ModelError naming `file` for text that is not tstn metadata, lacks a key, holds a
// malformed value, or describes an architecture out of range. A later schema comes back with only
// `schema` set, for the caller to refuse.
CheckpointInfo decode_checkpoint_info(const std::string& text, const std::string& file);

}  // namespace tstn::network
