// Checkpoints of the network (docs/design.md, Checkpoints): the architecture options and the
// template's faces as metadata, the generator, and for a training checkpoint the discriminator and
// both optimisers' state. Written atomically; a corrupt, foreign or mismatched file is refused with a
// tstn::ModelError naming it. Inference needs this header alone, not the trainer.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "tstn/geometry/mesh/mesh.h"
#include "tstn/network/model/checkpoint_info.h"
#include "tstn/network/model/modules.h"
#include "tstn/network/model/options.h"

namespace tstn::network {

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
