// The checkpoint file's archive, shared by the model's load_model/save_model and the trainer's
// save/resume so that both write and check the same metadata. torch's serialisation errors come
// back as tstn::ModelError naming the file.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <torch/serialize/archive.h>

#include "tstn/network/model/checkpoint.h"

namespace tstn::network::internal {

// FNV-1a (hex) over the bytes of the tensors, in order: the checkpoint's checksum of the generator's
// parameters and buffers, and the ranks' parameter digest in data-parallel training.
std::string tensors_checksum(const std::vector<torch::Tensor>& tensors);
// The generator's parameters, then its buffers, in registration order.
std::vector<torch::Tensor> generator_tensors(const Generator& generator);

// Throws tstn::ModelError naming `file` when info.checksum is set and the loaded tensors differ.
void verify_generator(const Generator& generator, const CheckpointInfo& info, const std::string& file);

// Writes the metadata ("meta") and the template's faces ("faces").
void write_checkpoint_header(torch::serialize::OutputArchive& archive, const CheckpointInfo& info,
                             const geometry::Faces& faces);
// Throws tstn::IoError when the file is missing and tstn::ModelError when it cannot be read.
torch::serialize::InputArchive open_checkpoint(const std::filesystem::path& path);
// The template's faces from a checkpoint's tensor, checked first for shape (#F, 3), an integer type
// and indices inside the num_vertices template. Throws tstn::ModelError naming `file`.
geometry::Faces faces_from_tensor(const torch::Tensor& faces, int num_vertices, const std::string& file);
// Throws tstn::ModelError without tstn metadata, with malformed metadata or with another schema.
CheckpointInfo read_checkpoint_info(torch::serialize::InputArchive& archive, const std::string& file);

}  // namespace tstn::network::internal
