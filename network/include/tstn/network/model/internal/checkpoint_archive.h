// The checkpoint file's archive, shared by the model's load_model/save_model and the trainer's
// save/resume so that both write and check the same metadata. torch's serialisation errors come
// back as tstn::ModelError naming the file.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <torch/serialize/archive.h>

#include "tstn/network/model/checkpoint.h"

namespace tstn::network::internal {

// FNV-1a (64 bits, printed in hex): the checkpoint's checksums and the ranks' parameter digest in
// data-parallel training. Tensors are hashed as their contiguous CPU bytes.
class Fnv1a {
 public:
  void add(const std::string& text);
  void add(const torch::Tensor& tensor);
  std::string hex() const;

 private:
  void add(const unsigned char* bytes, std::size_t size);
  std::uint64_t h_ = 1469598103934665603ull;
};

// FNV-1a over the bytes of the tensors, in order.
std::string tensors_checksum(const std::vector<torch::Tensor>& tensors);
// The generator's parameters, then its buffers, in registration order.
std::vector<torch::Tensor> generator_tensors(const Generator& generator);

// A checkpoint's metadata as read, and the text its checksum covers: the metadata without its
// checksum line.
struct CheckpointHeader {
  CheckpointInfo info;
  std::string covered_meta;
};

// The checksum of a schema-2 checkpoint: the metadata without its checksum line (so the training
// position, the architecture and the training checksum are covered), the faces and the generator's
// parameters and buffers.
std::string model_checksum(const std::string& covered_meta, const torch::Tensor& faces, const Generator& generator);

// Throws tstn::ModelError naming `file` when the loaded faces and generator do not match the
// checksum. A schema-2 checkpoint must have one; one of schema 1, written before tstn covered the
// metadata, is checked on its generator alone, and only when it has one.
void verify_model(const CheckpointHeader& header, const torch::Tensor& faces, const Generator& generator,
                  const std::string& file);

// Writes the metadata ("meta") and the template's faces ("faces"), with info.checksum set to the
// model checksum of the metadata, these faces and `generator`.
void write_checkpoint_header(torch::serialize::OutputArchive& archive, CheckpointInfo info, const geometry::Faces& faces,
                             const Generator& generator);
// Throws tstn::IoError when the file is missing and tstn::ModelError when it cannot be read, its
// records are damaged (internal/checkpoint_records.h) or libtorch refuses it.
torch::serialize::InputArchive open_checkpoint(const std::filesystem::path& path);
// The template's faces from a checkpoint's tensor, checked first for shape (#F, 3), an integer type
// and indices inside the num_vertices template. Throws tstn::ModelError naming `file`.
geometry::Faces faces_from_tensor(const torch::Tensor& faces, int num_vertices, const std::string& file);
// Throws tstn::ModelError without tstn metadata, with malformed metadata or with a schema this tstn
// does not read.
CheckpointHeader read_checkpoint_header(torch::serialize::InputArchive& archive, const std::string& file);

}  // namespace tstn::network::internal
