#include "tstn/network/model/checkpoint_info.h"

#include <map>
#include <sstream>

#include "tstn/geometry/core/error.h"
#include "tstn/geometry/core/internal/text_parse.h"

namespace tstn::network {

namespace {
constexpr std::size_t kMaxBodyLength = 4096;  // longer than any path a --body names
}  // namespace

std::string encode_checkpoint_info(const CheckpointInfo& info) {
  const NetworkOptions& o = info.network;
  std::ostringstream s;
  s << "format=tstn-checkpoint\nschema=" << info.schema << "\nnum_vertices=" << o.num_vertices
    << "\nwindow=" << o.window << "\nwidth=" << o.width << "\ntemporal=" << to_string(o.temporal)
    << "\npose_pool=" << to_string(o.pose_pool) << "\nglobal_hidden=" << o.global_hidden
    << "\nlstm_hidden=" << o.lstm_hidden << "\nlstm_layers=" << o.lstm_layers
    << "\npointwise_hidden=" << o.pointwise_hidden << "\npooled_discriminator=" << o.pooled_discriminator
    << "\nstep=" << info.step << "\nepoch=" << info.epoch << "\nseed=" << info.seed << "\nbody=" << info.body
    << "\ndecimate=" << info.decimate << "\n";
  // Written only when set, so that a paper model's metadata reads as it always did.
  if (o.global_codes) s << "global_codes=1\n";
  if (o.decoder != DecoderKind::kSpadain) s << "decoder=" << to_string(o.decoder) << "\n";
  if (o.output != OutputKind::kAbsolute) s << "output=" << to_string(o.output) << "\n";
  if (o.output == OutputKind::kSkinned) {
    s.precision(17);
    s << "num_joints=" << o.num_joints << "\nresidual_bound=" << o.residual_bound
      << "\npose_estimate=" << (o.pose_estimate ? 1 : 0) << "\n";
    if (o.carry_source) s << "carry_source=1\nshape_components=" << o.shape_components << "\n";
    if (o.given_source_rest) s << "given_source_rest=1\n";
  }
  if (!info.training_checksum.empty()) s << "training_checksum=" << info.training_checksum << "\n";
  // Last, so that the text the checksum covers is this text without its final line.
  if (!info.checksum.empty()) s << "checksum=" << info.checksum << "\n";
  return s.str();
}

CheckpointInfo decode_checkpoint_info(const std::string& text, const std::string& file) {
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
    if (info.schema < kOldestCheckpointSchema || info.schema > kCheckpointSchema) return info;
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
    o.global_codes = kv.count("global_codes") && kv["global_codes"] == "1";
    if (kv.count("decoder")) o.decoder = parse_decoder(kv["decoder"]);
    if (kv.count("output")) o.output = parse_output(kv["output"]);
    if (o.output == OutputKind::kSkinned) {
      o.num_joints = std::stoi(get("num_joints"));
      o.residual_bound = std::stod(get("residual_bound"));
      o.pose_estimate = get("pose_estimate") == "1";
      o.carry_source = kv.count("carry_source") && kv["carry_source"] == "1";
      if (o.carry_source) o.shape_components = std::stoi(get("shape_components"));
      o.given_source_rest = kv.count("given_source_rest") && kv["given_source_rest"] == "1";
      if (o.given_source_rest && info.schema < kGivenRestSchema) {
        throw ModelError("the checkpoint says given_source_rest under schema " + std::to_string(info.schema) +
                             ", which has no such field", {file}, "the file is damaged: restore it or train again");
      }
    }
    info.step = std::stoll(get("step"));
    info.epoch = std::stoi(get("epoch"));
    info.seed = std::stoull(get("seed"));
    info.body = kv.count("body") ? kv["body"] : "";
    // The body is shown in messages as a --body argument to give, so it is refused, not escaped,
    // when it could not be one: a control character, or longer than any path.
    if (info.body.size() > kMaxBodyLength || geometry::internal::has_control_characters(info.body)) {
      throw ModelError("the checkpoint's body (" + geometry::internal::printable(info.body) +
                           ") holds control characters or is over " + std::to_string(kMaxBodyLength) + " characters",
                       {file}, "the file is damaged; train again");
    }
    info.decimate = kv.count("decimate") ? std::stoi(kv["decimate"]) : 0;
    info.checksum = kv.count("checksum") ? kv["checksum"] : "";
    info.training_checksum = kv.count("training_checksum") ? kv["training_checksum"] : "";
    // Issue 29, defect 9: step -9223372036854775807 reached libtorch as an "internal error".
    if (info.step < 0 || info.step > (std::int64_t{1} << 40) || info.epoch < 0 || info.epoch > 10000000) {
      throw ModelError("the checkpoint's training position (step " + std::to_string(info.step) + ", epoch " +
                           std::to_string(info.epoch) + ") is out of range",
                       {file}, "the file is damaged; train again");
    }
    o.validate();
  } catch (const ModelError&) {
    throw;
  } catch (const InvalidInput& e) {
    throw ModelError("the checkpoint's architecture is out of range: " + e.reason(), {file},
                     "the file is damaged; train again");
  } catch (const std::exception& e) {
    throw ModelError(std::string("the checkpoint's metadata is malformed: ") + e.what(), {file});
  }
  return info;
}

}  // namespace tstn::network
