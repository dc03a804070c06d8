// Checkpoints of the network (docs/design.md, Checkpoints): the architecture options and the
// template's faces as metadata, the generator, and for a training checkpoint the discriminator and
// both optimisers' state. Written atomically; a corrupt, foreign or mismatched file is refused with a
// tstn::ModelError naming it. Inference needs this header alone, not the trainer.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "tstn/geometry/mesh/mesh.h"
#include "tstn/network/model/modules.h"
#include "tstn/network/model/options.h"

namespace tstn::network {

// Metadata stored with a checkpoint.
struct CheckpointInfo {
  int schema = 1;
  NetworkOptions network;
  std::int64_t step = 0;          // optimiser steps taken
  int epoch = 0;                  // epochs completed
  std::uint64_t seed = 1;
  std::string body;               // as load_body_model takes it; empty when unknown
  int decimate = 0;
};

// Reads a checkpoint's metadata and generator, for inference. Throws tstn::ModelError for a file
// that is not a tstn checkpoint, is corrupt, or has another schema.
struct LoadedModel {
  CheckpointInfo info;
  Generator generator{nullptr};
  geometry::Faces faces;  // the template's triangles
};
LoadedModel load_model(const std::filesystem::path& path, const std::string& device = "cpu");

// Writes an inference-only copy (metadata, template and generator; no discriminator or optimiser
// state), atomically: what gets shipped. Trainer::resume refuses it with a message saying so.
void save_model(const LoadedModel& model, const std::filesystem::path& path);

}  // namespace tstn::network
