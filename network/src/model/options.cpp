#include "tstn/network/model/options.h"

#include "tstn/geometry/core/error.h"

namespace tstn::network {

void NetworkOptions::validate() const {
  if (window < 1 || window > 8) throw InvalidInput("the window T must lie in [1, 8], got " + std::to_string(window));
  if (width < 8) throw InvalidInput("the width must be at least 8, got " + std::to_string(width));
  if (num_vertices < 0) throw InvalidInput("the vertex count cannot be negative");
  if (temporal == Temporal::kGlobal && num_vertices == 0) {
    throw InvalidInput("temporal=global flattens whole frames, so it needs the template's vertex count");
  }
  if (temporal == Temporal::kGlobal && pose_pool == PosePool::kMax) {
    throw InvalidInput("temporal=global depends on the vertex count, which pose_pool=max is meant to avoid",
                       {}, "use temporal=pointwise or none with pose_pool=max");
  }
  if (!pooled_discriminator && num_vertices == 0) {
    throw InvalidInput("the MLP discriminator needs the template's vertex count", {}, "or use the pooled discriminator");
  }
  if (pose_pool == PosePool::kMax && (global_codes || output == OutputKind::kDisplacement)) {
    throw InvalidInput("global_codes and output=displacement use the pose frame's own vertices, which pose_pool=max "
                       "lets differ from the identity's", {}, "use pose_pool=none with them");
  }
  if (output == OutputKind::kSkinned) {
    if (num_joints < 1 || num_joints > 512) {
      throw InvalidInput("output=skinned needs the rig's joint count, from 1 to 512, got " + std::to_string(num_joints));
    }
    if (num_vertices == 0) throw InvalidInput("output=skinned holds the body's rig, so it needs the template's vertex count");
    if (pose_pool == PosePool::kMax) {
      throw InvalidInput("output=skinned poses the template's own vertices, which pose_pool=max lets differ", {},
                         "use pose_pool=none");
    }
    if (decoder != DecoderKind::kMlp) {
      throw InvalidInput("output=skinned takes its residual from the MLP decoder, which starts at zero", {},
                         "use decoder=mlp");
    }
    if (!(residual_bound >= 0 && residual_bound <= 0.5)) {
      throw InvalidInput("the residual bound must lie in [0, 0.5] m (well below a limb's length), got " +
                         std::to_string(residual_bound));
    }
    if (carry_source && !pose_estimate) {
      throw InvalidInput("carry_source estimates the source's rest from its parts' rotations, which needs the pose "
                         "estimate", {}, "leave the pose estimate on");
    }
    if (carry_source && (shape_components < 1 || shape_components > 1024)) {
      throw InvalidInput("carry_source needs the rig's shape basis, 1 to 1024 columns, got " +
                         std::to_string(shape_components));
    }
    if (!carry_source && shape_components != 0) throw InvalidInput("shape_components is for carry_source only");
    if (!carry_source && given_source_rest) throw InvalidInput("given_source_rest is for carry_source only");
  } else if (num_joints != 0 || carry_source || shape_components != 0 || given_source_rest) {
    throw InvalidInput("num_joints, carry_source, shape_components and given_source_rest are for output=skinned only");
  }
  if (global_hidden < 1 || lstm_hidden < 1 || lstm_layers < 1 || pointwise_hidden < 1) {
    throw InvalidInput("hidden sizes and layer counts must be positive");
  }
  // Upper bounds far above the paper's sizes, so that a damaged checkpoint or a typo cannot ask for
  // hundreds of gigabytes (a width of 10^9 once did).
  auto at_most = [](const char* what, long value, long most) {
    if (value > most) {
      throw InvalidInput(std::string(what) + " is " + std::to_string(value) + ", more than the " + std::to_string(most) +
                         " tstn builds", {}, "the paper uses 1024; give a smaller value");
    }
  };
  at_most("the width", width, 16384);
  at_most("the vertex count", num_vertices, 1000000);
  at_most("global_hidden", global_hidden, 16384);
  at_most("lstm_hidden", lstm_hidden, 16384);
  at_most("lstm_layers", lstm_layers, 64);
  at_most("pointwise_hidden", pointwise_hidden, 4096);
}

int NetworkOptions::decoder_channels() const {
  return width + (temporal == Temporal::kNone ? 0 : 3) + 3 + (global_codes ? 3 * width + 3 : 0);
}

NetworkOptions single_frame_options(int num_vertices, int width) {
  NetworkOptions o;
  o.num_vertices = num_vertices;
  o.window = 1;
  o.width = width;
  o.temporal = Temporal::kNone;
  return o;
}

Temporal parse_temporal(const std::string& name) {
  if (name == "global") return Temporal::kGlobal;
  if (name == "pointwise") return Temporal::kPointwise;
  if (name == "none") return Temporal::kNone;
  throw InvalidInput("unknown temporal encoder '" + name + "'", {}, "use global, pointwise or none");
}

std::string to_string(Temporal t) {
  return t == Temporal::kGlobal ? "global" : t == Temporal::kPointwise ? "pointwise" : "none";
}

PosePool parse_pose_pool(const std::string& name) {
  if (name == "none") return PosePool::kNone;
  if (name == "max") return PosePool::kMax;
  throw InvalidInput("unknown pose pooling '" + name + "'", {}, "use none or max");
}

std::string to_string(PosePool p) { return p == PosePool::kMax ? "max" : "none"; }

DecoderKind parse_decoder(const std::string& name) {
  if (name == "spadain") return DecoderKind::kSpadain;
  if (name == "mlp") return DecoderKind::kMlp;
  throw InvalidInput("unknown decoder '" + name + "'", {}, "use spadain (the paper's) or mlp");
}

std::string to_string(DecoderKind d) { return d == DecoderKind::kMlp ? "mlp" : "spadain"; }

OutputKind parse_output(const std::string& name) {
  if (name == "absolute") return OutputKind::kAbsolute;
  if (name == "displacement") return OutputKind::kDisplacement;
  if (name == "skinned") return OutputKind::kSkinned;
  throw InvalidInput("unknown output '" + name + "'", {}, "use absolute (the paper's), displacement or skinned");
}

std::string to_string(OutputKind o) {
  return o == OutputKind::kDisplacement ? "displacement" : o == OutputKind::kSkinned ? "skinned" : "absolute";
}

}  // namespace tstn::network
