#include "tstn/network/model/checkpoint.h"

#include <caffe2/serialize/in_memory_adapter.h>
#include <caffe2/serialize/inline_container.h>
#include <torch/torch.h>


#include "tstn/geometry/core/atomic_file.h"
#include "tstn/geometry/core/error.h"
#include "tstn/geometry/core/internal/read_file.h"
#include "tstn/network/model/device.h"
#include "tstn/network/model/internal/checkpoint_archive.h"
#include "tstn/network/model/internal/checkpoint_records.h"
#include "tstn/network/model/skinning_rig.h"
#include "tstn/network/model/tensor_convert.h"

#include <sstream>
#include "shape_string.h"

namespace tstn::network {
namespace internal {
void Fnv1a::add(const unsigned char* bytes, std::size_t size) {
  for (std::size_t i = 0; i < size; ++i) h_ = (h_ ^ bytes[i]) * 1099511628211ull;
}

void Fnv1a::add(const std::string& text) { add(reinterpret_cast<const unsigned char*>(text.data()), text.size()); }

void Fnv1a::add(const torch::Tensor& tensor) {
  const auto c = tensor.detach().to(torch::kCPU).contiguous();
  add(static_cast<const unsigned char*>(c.data_ptr()), c.nbytes());
}

std::string Fnv1a::hex() const {
  std::ostringstream s;
  s << std::hex << h_;
  return s.str();
}

std::string tensors_checksum(const std::vector<torch::Tensor>& tensors) {
  Fnv1a h;
  for (const auto& t : tensors) h.add(t);
  return h.hex();
}

namespace {

// The metadata without its checksum line(s).
std::string without_checksum(const std::string& meta) {
  std::string out;
  std::size_t at = 0;
  while (at < meta.size()) {
    std::size_t end = meta.find('\n', at);
    end = end == std::string::npos ? meta.size() : end + 1;
    if (meta.compare(at, 9, "checksum=") != 0) out.append(meta, at, end - at);
    at = end;
  }
  return out;
}

constexpr const char* kDamagedHint = "the file is damaged (one flipped bit changes every output); restore it or train again";

}  // namespace

std::string model_checksum(const std::string& covered_meta, const torch::Tensor& faces, const Generator& generator) {
  Fnv1a h;
  h.add(covered_meta);
  h.add(faces);
  for (const auto& t : generator_tensors(generator)) h.add(t);
  return h.hex();
}

void verify_model(const CheckpointHeader& header, const torch::Tensor& faces, const Generator& generator,
                  const std::string& file) {
  const CheckpointInfo& info = header.info;
  if (info.schema == 1) {  // written before the checksum covered the metadata and faces
    if (!info.checksum.empty() && tensors_checksum(generator_tensors(generator)) != info.checksum) {
      throw ModelError("the generator's tensors do not match the checkpoint's checksum", {file}, kDamagedHint);
    }
    return;
  }
  if (info.checksum.empty()) {
    throw ModelError("the checkpoint's metadata has no checksum, which every schema-" + std::to_string(info.schema) +
                         " checkpoint carries", {file}, kDamagedHint);
  }
  if (model_checksum(header.covered_meta, faces, generator) != info.checksum) {
    throw ModelError("the checkpoint's metadata, faces or generator do not match its checksum", {file}, kDamagedHint);
  }
}

std::vector<torch::Tensor> generator_tensors(const Generator& generator) {
  std::vector<torch::Tensor> all = generator->parameters();
  for (const auto& b : generator->buffers()) all.push_back(b);
  return all;
}

geometry::Faces faces_from_tensor(const torch::Tensor& faces, int num_vertices, const std::string& file) {
  if (faces.dim() != 2 || faces.size(1) != 3 || faces.size(0) < 1) {
    throw ModelError("the checkpoint's faces tensor has shape " + shape_string(faces) + ", expected (#F, 3)", {file},
                     "the file is damaged; train again");
  }
  if (faces.scalar_type() != torch::kInt32 && faces.scalar_type() != torch::kInt64) {
    throw ModelError("the checkpoint's faces tensor is not integer", {file}, "the file is damaged; train again");
  }
  const auto f = faces.to(torch::kCPU).to(torch::kInt64).contiguous();
  const std::int64_t lo = f.min().item<std::int64_t>(), hi = f.max().item<std::int64_t>();
  if (lo < 0 || hi >= num_vertices) {
    throw ModelError("the checkpoint's faces index vertex " + std::to_string(lo < 0 ? lo : hi) + " of a " +
                         std::to_string(num_vertices) + "-vertex template",
                     {file}, "the file is damaged; train again");
  }
  geometry::Faces out(f.size(0), 3);
  const std::int64_t* p = f.data_ptr<std::int64_t>();
  for (Eigen::Index i = 0; i < out.size(); ++i) out.data()[i] = static_cast<int>(p[i]);
  return out;
}

void write_checkpoint_header(torch::serialize::OutputArchive& archive, CheckpointInfo info, const geometry::Faces& faces,
                             const Generator& generator) {
  info.schema = info.network.given_source_rest ? kGivenRestSchema : kPlainCheckpointSchema;
  info.checksum.clear();
  const torch::Tensor faces_tensor = to_tensor(faces);
  // The checksum line goes last, so the text without it is what encode writes without it.
  info.checksum = model_checksum(encode_checkpoint_info(info), faces_tensor, generator);
  archive.write("meta", c10::IValue(encode_checkpoint_info(info)));
  archive.write("faces", faces_tensor);
}

// The archive of a checkpoint file, with torch's errors turned into ours.
torch::serialize::InputArchive open_checkpoint(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw IoError("no such checkpoint", {path.string()});
  // The records and the tensors they declare are checked before libtorch sees them, from the same
  // bytes that it then reads.
  const std::string bytes = geometry::internal::read_file(path);
  const CheckpointRecordsReport records = check_checkpoint_records(bytes, path.string());
  // The deflated code records, inflated by libtorch's own reader (their sizes are bounded above),
  // are checked before libtorch compiles them.
  if (!records.deflated_code.empty()) {
    try {
      caffe2::serialize::PyTorchStreamReader reader(
          std::make_shared<caffe2::serialize::MemoryReadAdapter>(bytes.data(), static_cast<off_t>(bytes.size())));
      for (const std::string& name : records.deflated_code) {
        const auto [data, size] = reader.getRecord(name);
        check_checkpoint_code(std::string_view(static_cast<const char*>(data.get()), size), name, path.string());
      }
    } catch (const Error&) {
      throw;
    } catch (const std::exception&) {
      throw ModelError("the checkpoint's code records cannot be read: it is corrupt or not a tstn checkpoint",
                       {path.string()}, "train again or point at the right file");
    }
  }
  torch::serialize::InputArchive archive;
  try {
    archive.load_from(bytes.data(), bytes.size());
  } catch (const std::exception&) {  // c10::Error, or TorchScript's ErrorReport for garbage
    throw ModelError("the checkpoint cannot be read: it is corrupt or not a tstn checkpoint", {path.string()},
                     "train again or point at the right file");
  }
  return archive;
}

CheckpointHeader read_checkpoint_header(torch::serialize::InputArchive& archive, const std::string& file) {
  c10::IValue meta;
  try {
    archive.read("meta", meta);
  } catch (const std::exception&) {
    throw ModelError("the file has no tstn metadata", {file}, "it is not a tstn checkpoint");
  }
  if (!meta.isString()) throw ModelError("the checkpoint's metadata is not text", {file});
  CheckpointHeader header{decode_checkpoint_info(meta.toStringRef(), file), without_checksum(meta.toStringRef())};
  const int schema = header.info.schema;
  if (schema < kOldestCheckpointSchema || schema > kCheckpointSchema) {
    throw ModelError("the checkpoint has schema " + std::to_string(schema) + ", this tstn reads schemas " +
                         std::to_string(kOldestCheckpointSchema) + " to " + std::to_string(kCheckpointSchema),
                     {file}, "use the tstn version that wrote it, or retrain");
  }
  return header;
}

}  // namespace internal

void save_model(const LoadedModel& model, const std::filesystem::path& path) {
  torch::serialize::OutputArchive archive;
  torch::serialize::OutputArchive g;
  Generator copy(model.info.network);
  {
    // Save from CPU so that the file loads anywhere.
    torch::NoGradGuard no_grad;
    auto source = model.generator->named_parameters();
    for (auto& p : copy->named_parameters()) p.value().copy_(source[p.key()].to(torch::kCPU));
    auto buffers = model.generator->named_buffers();  // a skinned generator's rig
    for (auto& b : copy->named_buffers()) b.value().copy_(buffers[b.key()].to(torch::kCPU));
  }
  CheckpointInfo info = model.info;
  info.training_checksum.clear();  // an inference model keeps no training state
  internal::write_checkpoint_header(archive, info, model.faces, copy);
  copy->save(g);
  archive.write("generator", g);
  geometry::write_file_atomically(path, [&archive](std::ostream& out) { archive.save_to(out); });
}

LoadedModel load_model(const std::filesystem::path& path, const std::string& device) {
  const std::string file = path.string();
  auto archive = internal::open_checkpoint(path);
  const internal::CheckpointHeader header = internal::read_checkpoint_header(archive, file);
  LoadedModel m;
  m.info = header.info;
  m.generator = Generator(m.info.network);
  torch::Tensor faces;
  try {
    torch::serialize::InputArchive g;
    archive.read("generator", g);
    m.generator->load(g);
    archive.read("faces", faces);
    m.faces = internal::faces_from_tensor(faces, m.info.network.num_vertices, file);
  } catch (const ModelError&) {
    throw;
  } catch (const std::exception&) {
    throw ModelError("the checkpoint's generator does not load", {file}, "it is damaged; train again");
  }
  internal::verify_model(header, faces, m.generator, file);
  if (m.info.network.output == OutputKind::kSkinned) {
    try {
      m.generator->rig().validate(m.info.network.num_vertices);
    } catch (const InvalidInput& e) {
      throw ModelError("the checkpoint's rig is inconsistent: " + e.reason(), {file}, "it is damaged; train again");
    }
  }
  m.generator->to(select_device(device));
  m.generator->eval();
  return m;
}

}  // namespace tstn::network
