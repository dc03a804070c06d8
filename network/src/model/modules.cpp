#include "tstn/network/model/modules.h"

#include <algorithm>
#include <cmath>

#include <torch/torch.h>

#include "tstn/geometry/core/error.h"
#include "tstn/network/model/skinning.h"
#include "tstn/network/model/skinning_rig.h"
#include "tstn/network/model/source_rest.h"
#include "tstn/network/model/tensor_convert.h"
#include "shape_string.h"

namespace tstn::network {
torch::Tensor instance_norm(const torch::Tensor& x, double eps) {
  // at::instance_norm fuses the statistics and the normalisation (one pass, one saved tensor)
  // where the textbook expression keeps four full-size intermediates for the backward pass.
  return at::instance_norm(x, /*weight=*/{}, /*bias=*/{}, /*running_mean=*/{}, /*running_var=*/{},
                           /*use_input_stats=*/true, /*momentum=*/0.0, eps, /*cudnn_enabled=*/false);
}

PointwiseImpl::PointwiseImpl(int in, int out) {
  weight_ = register_parameter("weight", torch::empty({out, in}));
  bias_ = register_parameter("bias", torch::empty({out}));
  // torch::nn::Linear's initialisation, in its order, so seeded runs start where they used to.
  torch::NoGradGuard no_grad;
  torch::nn::init::kaiming_uniform_(weight_, std::sqrt(5.0));
  const double bound = 1.0 / std::sqrt(static_cast<double>(in));
  bias_.uniform_(-bound, bound);
}

torch::Tensor PointwiseImpl::forward(const torch::Tensor& x) {
  return torch::conv1d(x, weight_.unsqueeze(2), bias_);
}

SpatialEncoderImpl::SpatialEncoderImpl(int width)
    : fc1_(register_module("fc1", Pointwise(3, 64))),
      fc2_(register_module("fc2", Pointwise(64, 128))),
      fc3_(register_module("fc3", Pointwise(128, width))) {}

torch::Tensor SpatialEncoderImpl::forward(const torch::Tensor& x) {
  auto h = torch::leaky_relu(fc1_->forward(x), 0.2);
  h = torch::leaky_relu(fc2_->forward(h), 0.2);
  return torch::leaky_relu(fc3_->forward(h), 0.2);
}

TemporalEncoderImpl::TemporalEncoderImpl(const NetworkOptions& options) : options_(options) {
  if (options.temporal == Temporal::kGlobal) {
    const int flat = 3 * options.num_vertices;
    global_in_ = register_module("project_in", torch::nn::Linear(flat, options.global_hidden));
    lstm_ = register_module("lstm", torch::nn::LSTM(torch::nn::LSTMOptions(options.global_hidden, options.lstm_hidden)
                                                        .num_layers(options.lstm_layers)));
    out_ = register_module("project_out", torch::nn::Linear(options.lstm_hidden, flat));
  } else if (options.temporal == Temporal::kPointwise) {
    pointwise_in_ = register_module("project_in", Pointwise(options.width, options.pointwise_hidden));
    lstm_ = register_module("lstm", torch::nn::LSTM(torch::nn::LSTMOptions(options.pointwise_hidden, options.pointwise_hidden)));
    out_ = register_module("project_out", torch::nn::Linear(options.pointwise_hidden, 3));
  }
}

torch::Tensor TemporalEncoderImpl::forward(const torch::Tensor& pose, const torch::Tensor& features) {
  const int64_t B = pose.size(0), T = pose.size(1), N = pose.size(2);
  if (options_.temporal == Temporal::kGlobal) {
    auto h = torch::relu(global_in_->forward(pose.reshape({B, T, 3 * N})));  // [B, T, H]
    auto seq = std::get<0>(lstm_->forward(h.transpose(0, 1)));                // [T, B, hidden]
    auto y = torch::tanh(out_->forward(seq.transpose(0, 1))).reshape({B, T, N, 3});
    return y.permute({0, 1, 3, 2}).reshape({B * T, 3, N});
  }
  // Pointwise: every vertex's trajectory is one LSTM sequence, M vertices (or 1 pooled code).
  const int64_t M = features.size(2), P = options_.pointwise_hidden;
  auto h = torch::relu(pointwise_in_->forward(features));                         // [B T, P, M]
  auto seq = h.reshape({B, T, P, M}).permute({1, 0, 3, 2}).reshape({T, B * M, P});  // [T, B M, P]
  auto y = torch::tanh(out_->forward(std::get<0>(lstm_->forward(seq))));            // [T, B M, 3]
  return y.reshape({T, B, M, 3}).permute({1, 0, 3, 2}).reshape({B * T, 3, M});
}

AdaINImpl::AdaINImpl(int channels)
    : scale_(register_module("scale", Pointwise(3, channels))),
      bias_(register_module("bias", Pointwise(3, channels))) {}

torch::Tensor AdaINImpl::forward(const torch::Tensor& x, const torch::Tensor& identity) {
  // bias + norm * scale in one pass (addcmul): one full-size result instead of two.
  return torch::addcmul(bias_->forward(identity), instance_norm(x), scale_->forward(identity));
}

SpadainBlockImpl::SpadainBlockImpl(int c)
    : norm1_(register_module("norm1", AdaIN(c))), norm2_(register_module("norm2", AdaIN(c))),
      norm_skip_(register_module("norm_skip", AdaIN(c))),
      fc1_(register_module("fc1", Pointwise(c, c))), fc2_(register_module("fc2", Pointwise(c, c))),
      fc_skip_(register_module("fc_skip", Pointwise(c, c))) {}

torch::Tensor SpadainBlockImpl::forward(const torch::Tensor& x, const torch::Tensor& identity) {
  // The ReLUs run in place on AdaIN's fresh outputs, which addcmul's backward does not need: one
  // full-size tensor less per AdaIN. It saves memory, not time (tstn bench network --micro times
  // both forms alike; docs/performance.md).
  auto h = fc1_->forward(norm1_->forward(x, identity).relu_());
  h = fc2_->forward(norm2_->forward(h, identity).relu_());
  const auto skip = fc_skip_->forward(norm_skip_->forward(x, identity).relu_());
  return h + skip;
}

DecoderImpl::DecoderImpl(int c)
    : fc1_(register_module("fc1", Pointwise(c, c))),
      fc2_(register_module("fc2", Pointwise(c, c / 2))),
      fc3_(register_module("fc3", Pointwise(c / 2, c / 4))),
      fc4_(register_module("fc4", Pointwise(c / 4, 3))),
      block1_(register_module("block1", SpadainBlock(c))),
      block2_(register_module("block2", SpadainBlock(c / 2))),
      block3_(register_module("block3", SpadainBlock(c / 4))) {}

torch::Tensor DecoderImpl::forward(const torch::Tensor& z, const torch::Tensor& identity) {
  auto h = block1_->forward(instance_norm(fc1_->forward(z)), identity);
  h = block2_->forward(instance_norm(fc2_->forward(h)), identity);
  h = block3_->forward(instance_norm(fc3_->forward(h)), identity);
  return 2.0 * torch::tanh(fc4_->forward(h));
}

MlpDecoderImpl::MlpDecoderImpl(int c, int w, bool zero_output)
    : fc1_(register_module("fc1", Pointwise(c, w))),
      fc2_(register_module("fc2", Pointwise(w, w / 2))),
      fc3_(register_module("fc3", Pointwise(w / 2, w / 4))),
      fc4_(register_module("fc4", Pointwise(w / 4, 3))) {
  if (zero_output) {
    torch::NoGradGuard no_grad;
    for (auto& p : fc4_->parameters()) p.zero_();
  }
}

torch::Tensor MlpDecoderImpl::forward(const torch::Tensor& z) {
  auto h = torch::relu(fc1_->forward(z));
  h = torch::relu(fc2_->forward(h));
  h = torch::relu(fc3_->forward(h));
  return 2.0 * torch::tanh(fc4_->forward(h));
}

PoseHeadImpl::PoseHeadImpl(const NetworkOptions& options) : options_(options) {
  const int J = options.num_joints, H = options.lstm_hidden;
  in_ = register_module("project_in", torch::nn::Linear(options.width + 6 * J, H));
  if (options.temporal != Temporal::kNone) {
    lstm_ = register_module("lstm", torch::nn::LSTM(torch::nn::LSTMOptions(H, H).num_layers(options.lstm_layers)));
  }
  out_ = register_module("project_out", torch::nn::Linear(H, 6 * J));
  // An untrained head keeps the starting rotations.
  torch::NoGradGuard no_grad;
  for (auto& p : out_->parameters()) p.zero_();
}

torch::Tensor PoseHeadImpl::forward(const torch::Tensor& code, const torch::Tensor& start) {
  const int64_t B = code.size(0), T = code.size(1), J = options_.num_joints;
  auto h = torch::relu(in_->forward(torch::cat({code, rotation_to_6d(start).reshape({B, T, 6 * J})}, 2)));  // [B, T, H]
  if (lstm_) h = std::get<0>(lstm_->forward(h.transpose(0, 1))).transpose(0, 1);
  const auto identity = torch::tensor({1.0, 0.0, 0.0, 0.0, 1.0, 0.0}, code.options());
  const auto correction = rotation_from_6d(out_->forward(h).reshape({B, T, J, 6}) + identity);
  return torch::matmul(start, correction);
}

GeneratorImpl::GeneratorImpl(const NetworkOptions& options) : options_(options) {
  options.validate();
  spatial_ = register_module("spatial", SpatialEncoder(options.width));
  if (options.temporal != Temporal::kNone) temporal_ = register_module("temporal", TemporalEncoder(options));
  const bool skinned = options.output == OutputKind::kSkinned;
  // Registered after the paper's modules, so that a paper model's seeded initialisation is unchanged.
  if (options.decoder == DecoderKind::kMlp) {
    mlp_decoder_ = register_module("decoder", MlpDecoder(options.decoder_channels(), options.width, skinned));
  } else {
    decoder_ = register_module("decoder", Decoder(options.decoder_channels()));
  }
  if (options.global_codes) identity_spatial_ = register_module("identity_spatial", SpatialEncoder(options.width));
  if (skinned) {
    pose_head_ = register_module("pose_head", PoseHead(options));
    const int64_t N = options.num_vertices, J = options.num_joints;
    rig_weights_ = register_buffer("rig_weights", torch::zeros({N, J}));
    rig_regressor_ = register_buffer("rig_regressor", torch::zeros({J, N}));
    rig_rest_ = register_buffer("rig_rest", torch::zeros({N, 3}));
    rig_parents_ = register_buffer("rig_parents", torch::full({J}, -1, torch::kInt64));
    if (options.carry_source) {
      rig_shape_basis_ = register_buffer("rig_shape_basis", torch::zeros({3 * N, options.shape_components}));
      rig_pair_index_ = register_buffer("rig_pair_index", torch::zeros({N, kRigidNeighbours}, torch::kInt64));
      rig_pair_weight_ = register_buffer("rig_pair_weight", torch::zeros({N, kRigidNeighbours}));
    }
  }
}

void GeneratorImpl::set_rig(const SkinningRig& rig) {
  if (options_.output != OutputKind::kSkinned) throw InvalidInput("only a skinned generator holds a rig");
  rig.validate(options_.num_vertices);
  if (rig.num_joints() != options_.num_joints) {
    throw InvalidInput("the rig has " + std::to_string(rig.num_joints()) + " joints, the generator was built for " +
                       std::to_string(options_.num_joints));
  }
  torch::NoGradGuard no_grad;
  const auto device = rig_weights_.device();
  rig_weights_.copy_(matrix_to_tensor(rig.weights, torch::kFloat32, device));
  rig_regressor_.copy_(matrix_to_tensor(rig.joint_regressor, torch::kFloat32, device));
  rig_rest_.copy_(to_tensor(rig.template_rest, torch::kFloat32, device));
  if (options_.carry_source) {
    if (rig.shape_basis.cols() != options_.shape_components) {
      throw InvalidInput("the rig's shape basis has " + std::to_string(rig.shape_basis.cols()) +
                         " columns, the generator was built for " + std::to_string(options_.shape_components));
    }
    rig_shape_basis_.copy_(matrix_to_tensor(rig.shape_basis, torch::kFloat32, device));
    const RigidPairs pairs = rigid_pairs(rig_rest_, rig_weights_, kRigidNeighbours);
    rig_pair_index_.copy_(pairs.index);
    rig_pair_weight_.copy_(pairs.weight);
  }
  std::vector<std::int64_t> parents(rig.parents.begin(), rig.parents.end());
  rig_parents_.copy_(torch::tensor(parents, torch::kInt64));
}

SkinningRig GeneratorImpl::rig() const {
  if (options_.output != OutputKind::kSkinned) throw InvalidInput("only a skinned generator holds a rig");
  SkinningRig rig;
  const auto parents = rig_parents_.to(torch::kCPU).contiguous();
  rig.parents.assign(parents.data_ptr<std::int64_t>(), parents.data_ptr<std::int64_t>() + parents.numel());
  rig.weights = tensor_to_matrix(rig_weights_);
  rig.joint_regressor = tensor_to_matrix(rig_regressor_);
  rig.template_rest = to_vertices(rig_rest_);
  if (options_.carry_source) rig.shape_basis = tensor_to_matrix(rig_shape_basis_);
  return rig;
}

torch::Tensor GeneratorImpl::forward(const torch::Tensor& pose_in, const torch::Tensor& identity_in,
                                     const torch::Tensor& source_rest) {
  return forward_parts(pose_in, identity_in, source_rest).vertices;
}

namespace {

// M of F frames spread evenly: the first and the last, and M - 2 between (frame 0 alone for M = 1).
torch::Tensor spread_frames(int64_t F, int64_t M, const torch::Device& device) {
  return torch::round(torch::linspace(0, static_cast<double>(F - 1), M, torch::kFloat64)).to(torch::kInt64).to(device);
}

}  // namespace

std::vector<std::int64_t> GeneratorImpl::rig_parents() const {
  const auto parents = rig_parents_.to(torch::kCPU).contiguous();
  return {parents.data_ptr<std::int64_t>(), parents.data_ptr<std::int64_t>() + parents.numel()};
}

torch::Tensor GeneratorImpl::estimate_source_rest(const torch::Tensor& frames) const {
  if (!options_.carry_source) throw InvalidInput("only a carry_source generator estimates the source's rest");
  require_rig();
  if (frames.dim() != 3 || frames.size(0) == 0 || frames.size(1) != options_.num_vertices || frames.size(2) != 3) {
    throw InvalidInput("the source rest estimate takes frames [F, " + std::to_string(options_.num_vertices) +
                       ", 3], got " + internal::shape_string(frames));
  }
  const int64_t F = frames.size(0);
  const auto Y = frames.index_select(0, spread_frames(F, std::min(F, kSourceRestFrames), frames.device()))
                     .to(rig_rest_.device(), rig_rest_.scalar_type());
  const auto by_pairs = fit_shared_rest_shape(Y, rig_rest_, rig_shape_basis_, {rig_pair_index_, rig_pair_weight_});
  // A model trained on the true rest wants an estimate as near it as can be had: the pair fit,
  // refined through the skinning. One trained on the pair fit keeps the estimate it learned on.
  if (!options_.given_source_rest) return by_pairs;
  const auto some = spread_frames(Y.size(0), std::min(Y.size(0), kSkinningFitFrames), Y.device());
  return refine_rest_by_skinning(Y.index_select(0, some), by_pairs, rig_rest_, rig_shape_basis_,
                                 {rig_weights_, rig_regressor_, rig_parents()});
}

void GeneratorImpl::require_rig() const {
  if (rig_weights_.abs().sum().item<double>() == 0) {
    throw InvalidInput("this skinned generator has no rig", {}, "set_rig() with its body's rig before using it");
  }
}

GeneratorOutput GeneratorImpl::forward_parts(const torch::Tensor& pose_in, const torch::Tensor& identity_in,
                                             const torch::Tensor& given_source_rest) {
  check_inputs(pose_in, identity_in);
  torch::Tensor features;
  const auto out = decode(pose_in, identity_in, features);
  if (options_.output == OutputKind::kSkinned) return skin(pose_in, identity_in, features, out, given_source_rest);
  GeneratorOutput result;
  result.vertices = out;
  return result;
}

void GeneratorImpl::check_inputs(const torch::Tensor& pose_in, const torch::Tensor& identity_in) const {
  if (pose_in.dim() != 4 || pose_in.size(3) != 3 || identity_in.dim() != 3 || identity_in.size(2) != 3 ||
      pose_in.size(0) != identity_in.size(0)) {
    throw InvalidInput("the generator takes a pose window [B, T, N, 3] and an identity [B, N, 3], got " +
                       internal::shape_string(pose_in) + " and " + internal::shape_string(identity_in));
  }
  const int64_t T = pose_in.size(1), N = pose_in.size(2), Nid = identity_in.size(1);
  if (T != options_.window) {
    throw InvalidInput("the window has " + std::to_string(T) + " frames, the model was built for T = " +
                       std::to_string(options_.window));
  }
  if (options_.pose_pool == PosePool::kNone && N != Nid) {
    throw InvalidInput("the pose has " + std::to_string(N) + " vertices and the identity " + std::to_string(Nid) +
                       "; they must match unless pose_pool=max");
  }
  if (options_.temporal == Temporal::kGlobal && N != options_.num_vertices) {
    throw InvalidInput("the pose has " + std::to_string(N) + " vertices, the model's template " +
                       std::to_string(options_.num_vertices));
  }
}

torch::Tensor GeneratorImpl::decode(const torch::Tensor& pose_in, const torch::Tensor& identity_in,
                                    torch::Tensor& features) {
  const int64_t B = pose_in.size(0), T = pose_in.size(1), N = pose_in.size(2), Nid = identity_in.size(1);
  // Coordinates are halved before the network; the decoder's 2 tanh spans the result.
  const auto pose = 0.5 * pose_in;
  const auto frames = pose.reshape({B * T, N, 3}).transpose(1, 2);  // [B T, 3, N]
  const auto id = (0.5 * identity_in).transpose(1, 2).unsqueeze(1).expand({B, T, 3, Nid}).reshape({B * T, 3, Nid});
  features = spatial_->forward(frames);  // [B T, W, N]
  if (options_.pose_pool == PosePool::kMax) features = std::get<0>(features.max(2, /*keepdim=*/true));  // [B T, W, 1]
  std::vector<torch::Tensor> parts;
  parts.push_back(features.expand({B * T, options_.width, Nid}));
  if (options_.temporal != Temporal::kNone) {
    parts.push_back(temporal_->forward(pose, features).expand({B * T, 3, Nid}));
  }
  parts.push_back(id);
  if (options_.global_codes) {
    // N == N_id here (validate() refuses pose_pool=max with global codes).
    const auto id_features = identity_spatial_->forward(id);  // [B T, W, N]
    parts.push_back(id_features);
    parts.push_back(std::get<0>(features.max(2, /*keepdim=*/true)).expand({B * T, options_.width, Nid}));
    parts.push_back(std::get<0>(id_features.max(2, /*keepdim=*/true)).expand({B * T, options_.width, Nid}));
    parts.push_back(frames);
  }
  const auto z = torch::cat(parts, 1);  // [B T, C, N_id]
  const auto decoded = options_.decoder == DecoderKind::kMlp ? mlp_decoder_->forward(z) : decoder_->forward(z, id);
  auto out = decoded.reshape({B, T, 3, Nid}).transpose(2, 3);  // [B, T, N_id, 3] metres
  if (options_.output == OutputKind::kDisplacement) out = out + pose_in;
  return out;
}

torch::Tensor GeneratorImpl::start_rotations(const torch::Tensor& pose_frames, const torch::Tensor& given_source_rest,
                                             const std::vector<std::int64_t>& parents, torch::Tensor& source_rest) const {
  if (options_.carry_source) {
    // The source's own rest, then its parts' rotations against it (not the template's).
    if (given_source_rest.defined()) {
      const int64_t BT = pose_frames.size(0), N = pose_frames.size(1), T = options_.window;
      if (given_source_rest.dim() != 3 || given_source_rest.size(0) * T != BT || given_source_rest.size(1) != N ||
          given_source_rest.size(2) != 3) {
        throw InvalidInput("the source rest for " + std::to_string(BT / T) + " windows of " + std::to_string(N) +
                           " vertices is [" + std::to_string(BT / T) + ", " + std::to_string(N) + ", 3], got " +
                           internal::shape_string(given_source_rest));
      }
      source_rest = given_source_rest.to(pose_frames.options()).unsqueeze(1).expand({BT / T, T, N, 3}).reshape({BT, N, 3});
    } else {
      source_rest = fit_rest_shape(pose_frames, rig_rest_, rig_shape_basis_, {rig_pair_index_, rig_pair_weight_});
    }
    return local_rotations(part_rotations(source_rest, pose_frames, rig_weights_, parents), parents);
  }
  if (options_.pose_estimate) {
    return local_rotations(part_rotations(rig_rest_, pose_frames, rig_weights_, parents), parents);
  }
  return torch::eye(3, pose_frames.options()).expand({pose_frames.size(0), options_.num_joints, 3, 3});
}

GeneratorOutput GeneratorImpl::skin(const torch::Tensor& pose_in, const torch::Tensor& identity_in,
                                    const torch::Tensor& features, const torch::Tensor& out,
                                    const torch::Tensor& given_source_rest) {
  // The identity's rest posed by the head's rotations, plus the bounded residual.
  const int64_t B = pose_in.size(0), T = pose_in.size(1), N = pose_in.size(2), J = options_.num_joints;
  const std::vector<std::int64_t> parents = rig_parents();
  require_rig();
  const auto pose_frames = pose_in.reshape({B * T, N, 3});
  torch::Tensor source_rest;
  const auto start = start_rotations(pose_frames, given_source_rest, parents, source_rest);
  const auto code = std::get<0>(features.max(2)).reshape({B, T, options_.width});
  GeneratorOutput result;
  result.rotations = pose_head_->forward(code, start.reshape({B, T, J, 3, 3}));
  const auto joints = torch::matmul(rig_regressor_, identity_in);  // [B, J, 3]
  result.skinned = skin_vertices(identity_in.unsqueeze(1).expand({B, T, N, 3}).reshape({B * T, N, 3}),
                                joints.unsqueeze(1).expand({B, T, J, 3}).reshape({B * T, J, 3}),
                                result.rotations.reshape({B * T, J, 3, 3}), rig_weights_, parents)
                      .reshape({B, T, N, 3});
  if (options_.carry_source) {
    const auto source_joints = torch::matmul(rig_regressor_, source_rest);  // [B T, J, 3]
    const auto source_posed = skin_vertices(source_rest, source_joints, result.rotations.reshape({B * T, J, 3, 3}),
                                            rig_weights_, parents);
    // Both poses leave the root joint in place; the frame is centred: the difference is taken with
    // the frame moved onto the posed estimate, so that `carried` holds motion, not an offset.
    result.carried = (pose_frames - pose_frames.mean(1, true) + source_posed.mean(1, true) - source_posed)
                         .reshape({B, T, N, 3});
    result.source_rest = source_rest.reshape({B, T, N, 3});
    result.skinned = result.skinned + result.carried;
  }
  result.residual = (0.5 * options_.residual_bound) * out;  // the decoder's 2 tanh spans the bound
  result.vertices = centre_frames(result.skinned + result.residual);
  return result;
}

DiscriminatorImpl::DiscriminatorImpl(const NetworkOptions& options) : options_(options) {
  if (options.pooled_discriminator) {
    fc1_ = register_module("fc1", torch::nn::Linear(3, 64));
    fc2_ = register_module("fc2", torch::nn::Linear(64, 128));
    fc3_ = register_module("fc3", torch::nn::Linear(128, 1));
  } else {
    if (options.num_vertices <= 0) throw InvalidInput("the MLP discriminator needs the vertex count");
    fc1_ = register_module("fc1", torch::nn::Linear(3 * options.num_vertices, 512));
    fc2_ = register_module("fc2", torch::nn::Linear(512, 128));
    fc3_ = register_module("fc3", torch::nn::Linear(128, 1));
  }
}

torch::Tensor DiscriminatorImpl::forward(const torch::Tensor& frames_in) {
  if (frames_in.dim() != 3 || frames_in.size(2) != 3) {
    throw InvalidInput("the discriminator takes frames [B, N, 3], got " + internal::shape_string(frames_in));
  }
  const auto frames = 0.5 * frames_in;
  if (options_.pooled_discriminator) {
    auto h = torch::relu(fc2_->forward(torch::relu(fc1_->forward(frames))));
    return torch::sigmoid(fc3_->forward(std::get<0>(h.max(1))));
  }
  if (frames.size(1) != options_.num_vertices) {
    throw InvalidInput("the discriminator was built for " + std::to_string(options_.num_vertices) +
                       " vertices, got " + std::to_string(frames.size(1)));
  }
  auto h = torch::relu(fc1_->forward(frames.reshape({frames.size(0), -1})));
  h = torch::relu(fc2_->forward(h));
  return torch::sigmoid(fc3_->forward(h));
}

std::int64_t count_parameters(const torch::nn::Module& module) {
  std::int64_t n = 0;
  for (const auto& p : module.parameters()) n += p.numel();
  return n;
}

}  // namespace tstn::network
