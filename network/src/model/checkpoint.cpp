#include "tstn/network/model/checkpoint.h"

#include <torch/torch.h>

#include <map>
#include <sstream>

#include "tstn/geometry/core/atomic_file.h"
#include "tstn/geometry/core/error.h"
#include "tstn/network/model/device.h"
#include "tstn/network/model/internal/checkpoint_archive.h"
#include "tstn/network/model/tensor_convert.h"
#include "shape_string.h"

namespace tstn::network {
namespace internal {
namespace {

// Checkpoint metadata as "key=value" lines: readable, and needs no JSON library.
std::string encode(const CheckpointInfo& info) {
  const NetworkOptions& o = info.network;
  std::ostringstream s;
  s << "format=tstn-checkpoint\nschema=" << info.schema << "\nnum_vertices=" << o.num_vertices
    << "\nwindow=" << o.window << "\nwidth=" << o.width << "\ntemporal=" << to_string(o.temporal)
    << "\npose_pool=" << to_string(o.pose_pool) << "\nglobal_hidden=" << o.global_hidden
    << "\nlstm_hidden=" << o.lstm_hidden << "\nlstm_layers=" << o.lstm_layers
    << "\npointwise_hidden=" << o.pointwise_hidden << "\npooled_discriminator=" << o.pooled_discriminator
    << "\nstep=" << info.step << "\nepoch=" << info.epoch << "\nseed=" << info.seed << "\nbody=" << info.body
    << "\ndecimate=" << info.decimate << "\n";
  return s.str();
}

CheckpointInfo decode(const std::string& text, const std::string& file) {
  std::map<std::string, std::string> kv;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    const auto eq = line.find('=');
    if (eq != std::string::npos) kv[line.substr(0, eq)] = line.substr(eq + 1);
  }
  if (kv["format"] != "tstn-checkpoint") throw ModelError("not a tstn checkpoint", {file});
  auto get = [&](const char* k) -> const std::string& {
    const auto it = kv.find(k);
    if (it == kv.end()) throw ModelError(std::string("the checkpoint's metadata lacks '") + k + "'", {file});
    return it->second;
  };
  CheckpointInfo info;
  try {
    info.schema = std::stoi(get("schema"));
    // A later schema may name its fields differently: say so before reading them.
    if (info.schema != kCheckpointSchema) return info;
    NetworkOptions& o = info.network;
    o.num_vertices = std::stoi(get("num_vertices"));
    o.window = std::stoi(get("window"));
    o.width = std::stoi(get("width"));
    o.temporal = parse_temporal(get("temporal"));
    o.pose_pool = parse_pose_pool(get("pose_pool"));
    o.global_hidden = std::stoi(get("global_hidden"));
    o.lstm_hidden = std::stoi(get("lstm_hidden"));
    o.lstm_layers = std::stoi(get("lstm_layers"));
    o.pointwise_hidden = std::stoi(get("pointwise_hidden"));
    o.pooled_discriminator = get("pooled_discriminator") == "1";
    info.step = std::stoll(get("step"));
    info.epoch = std::stoi(get("epoch"));
    info.seed = std::stoull(get("seed"));
    info.body = kv.count("body") ? kv["body"] : "";
    info.decimate = kv.count("decimate") ? std::stoi(kv["decimate"]) : 0;
  } catch (const ModelError&) {
    throw;
  } catch (const std::exception& e) {
    throw ModelError(std::string("the checkpoint's metadata is malformed: ") + e.what(), {file});
  }
  return info;
}

}  // namespace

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

void write_checkpoint_header(torch::serialize::OutputArchive& archive, const CheckpointInfo& info,
                             const geometry::Faces& faces) {
  archive.write("meta", c10::IValue(encode(info)));
  archive.write("faces", to_tensor(faces));
}

// The archive of a checkpoint file, with torch's errors turned into ours.
torch::serialize::InputArchive open_checkpoint(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw IoError("no such checkpoint", {path.string()});
  torch::serialize::InputArchive archive;
  try {
    archive.load_from(path.string());
  } catch (const std::exception&) {  // c10::Error, or TorchScript's ErrorReport for garbage
    throw ModelError("the checkpoint cannot be read: it is corrupt or not a tstn checkpoint", {path.string()},
                     "train again or point at the right file");
  }
  return archive;
}

CheckpointInfo read_checkpoint_info(torch::serialize::InputArchive& archive, const std::string& file) {
  c10::IValue meta;
  try {
    archive.read("meta", meta);
  } catch (const std::exception&) {
    throw ModelError("the file has no tstn metadata", {file}, "it is not a tstn checkpoint");
  }
  if (!meta.isString()) throw ModelError("the checkpoint's metadata is not text", {file});
  CheckpointInfo info = decode(meta.toStringRef(), file);
  if (info.schema != kCheckpointSchema) {
    throw ModelError("the checkpoint has schema " + std::to_string(info.schema) + ", this tstn reads schema " +
                     std::to_string(kCheckpointSchema), {file}, "use the tstn version that wrote it, or retrain");
  }
  return info;
}

}  // namespace internal

void save_model(const LoadedModel& model, const std::filesystem::path& path) {
  torch::serialize::OutputArchive archive;
  internal::write_checkpoint_header(archive, model.info, model.faces);
  torch::serialize::OutputArchive g;
  Generator copy(model.info.network);
  {
    // Save from CPU so that the file loads anywhere.
    torch::NoGradGuard no_grad;
    auto source = model.generator->named_parameters();
    for (auto& p : copy->named_parameters()) p.value().copy_(source[p.key()].to(torch::kCPU));
  }
  copy->save(g);
  archive.write("generator", g);
  geometry::write_file_atomically(path, [&archive](std::ostream& out) { archive.save_to(out); });
}

LoadedModel load_model(const std::filesystem::path& path, const std::string& device) {
  const std::string file = path.string();
  auto archive = internal::open_checkpoint(path);
  LoadedModel m;
  m.info = internal::read_checkpoint_info(archive, file);
  m.generator = Generator(m.info.network);
  try {
    torch::serialize::InputArchive g;
    archive.read("generator", g);
    m.generator->load(g);
    torch::Tensor faces;
    archive.read("faces", faces);
    m.faces = internal::faces_from_tensor(faces, m.info.network.num_vertices, file);
  } catch (const ModelError&) {
    throw;
  } catch (const std::exception&) {
    throw ModelError("the checkpoint's generator does not load", {file}, "it is damaged; train again");
  }
  m.generator->to(select_device(device));
  m.generator->eval();
  return m;
}

}  // namespace tstn::network
