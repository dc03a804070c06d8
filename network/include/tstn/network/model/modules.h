// The modules of the Temporal Shape Transfer Network (Regateiro and Boyer, 3DV 2022): the spatial
// encoder E_s, the temporal encoder E_t, the SPAdaIN decoder G and the discriminator D.
// The public forwards take and return channels-last windows [B, T, N, 3]. Inside, per-vertex
// features are channels-first [B, C, N] and the pointwise layers are 1x1 convolutions, which
// libtorch runs through oneDNN, faster than a Linear layer on [B N, C] (`tstn bench network`
// measures both; docs/design.md, Network). Their parameters keep a Linear layer's names and shapes.
// Submodule names are the checkpoint format: never rename one.
#pragma once

#include <cstdint>
#include <vector>

#include <torch/nn/module.h>
#include <torch/nn/modules/container/sequential.h>
#include <torch/nn/modules/linear.h>
#include <torch/nn/modules/rnn.h>
#include <torch/nn/pimpl.h>

#include "tstn/network/model/options.h"

namespace tstn::network {

// Instance normalisation over the vertices of each channel, without affine parameters:
// x [B, C, N] -> (x - mean_N) / sqrt(var_N + eps), with the biased variance.
torch::Tensor instance_norm(const torch::Tensor& x, double eps = 1e-5);

// A pointwise (1x1 convolution) layer on channels-first features: [B, in, N] -> [B, out, N].
// Parameters "weight" [out, in] and "bias" [out], initialised as torch::nn::Linear does.
class PointwiseImpl : public torch::nn::Module {
 public:
  PointwiseImpl(int in, int out);
  torch::Tensor forward(const torch::Tensor& x);

 private:
  torch::Tensor weight_, bias_;
};
TORCH_MODULE(Pointwise);

// E_s: pointwise 3 -> 64 -> 128 -> width with leaky ReLU; one feature per vertex and frame.
class SpatialEncoderImpl : public torch::nn::Module {
 public:
  explicit SpatialEncoderImpl(int width);
  torch::Tensor forward(const torch::Tensor& x);  // [B, 3, N] -> [B, width, N]

 private:
  Pointwise fc1_{nullptr}, fc2_{nullptr}, fc3_{nullptr};
};
TORCH_MODULE(SpatialEncoder);

// E_t. global: the whole frame flattened (3N) through Linear -> ReLU -> LSTM over the window's
// frames -> Linear -> tanh, three channels per vertex. pointwise: an LSTM over each vertex's
// feature trajectory, shared across vertices. none: no module (forward is never called).
class TemporalEncoderImpl : public torch::nn::Module {
 public:
  explicit TemporalEncoderImpl(const NetworkOptions& options);
  // pose [B, T, N, 3] (halved), features [B T, width, M] (M = N, or 1 when pooled)
  // -> [B T, 3, N or M]
  torch::Tensor forward(const torch::Tensor& pose, const torch::Tensor& features);

 private:
  NetworkOptions options_;
  torch::nn::Linear global_in_{nullptr}, out_{nullptr};
  Pointwise pointwise_in_{nullptr};
  torch::nn::LSTM lstm_{nullptr};
};
TORCH_MODULE(TemporalEncoder);

// AdaIN conditioned on the identity: instance-normalises x and applies a per-vertex scale and bias
// computed from the identity's xyz by two pointwise layers. x [B, C, N], identity [B, 3, N].
class AdaINImpl : public torch::nn::Module {
 public:
  explicit AdaINImpl(int channels);
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& identity);

 private:
  Pointwise scale_{nullptr}, bias_{nullptr};
};
TORCH_MODULE(AdaIN);

// SPAdaIN residual block: main path AdaIN -> ReLU -> fc -> AdaIN -> ReLU -> fc, plus a residual
// path AdaIN -> ReLU -> fc, added.
class SpadainBlockImpl : public torch::nn::Module {
 public:
  explicit SpadainBlockImpl(int channels);
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& identity);

 private:
  AdaIN norm1_{nullptr}, norm2_{nullptr}, norm_skip_{nullptr};
  Pointwise fc1_{nullptr}, fc2_{nullptr}, fc_skip_{nullptr};
};
TORCH_MODULE(SpadainBlock);

// G: fc C -> C, IN, SPAdaIN; fc -> C/2, IN, SPAdaIN; fc -> C/4, IN, SPAdaIN; fc -> 3, 2 tanh.
class DecoderImpl : public torch::nn::Module {
 public:
  explicit DecoderImpl(int channels);
  torch::Tensor forward(const torch::Tensor& z, const torch::Tensor& identity);  // [B, C, N], [B, 3, N]

 private:
  Pointwise fc1_{nullptr}, fc2_{nullptr}, fc3_{nullptr}, fc4_{nullptr};
  SpadainBlock block1_{nullptr}, block2_{nullptr}, block3_{nullptr};
};
TORCH_MODULE(Decoder);

// The MLP decoder (NetworkOptions::decoder = mlp): pointwise C -> W -> W/2 -> W/4 -> 3 with ReLU,
// 2 tanh at the end, as the SPAdaIN decoder's range.
class MlpDecoderImpl : public torch::nn::Module {
 public:
  // zero_output: the last layer starts at zero, so that an untrained decoder outputs 0 (the
  // skinned generator's residual).
  MlpDecoderImpl(int channels, int width, bool zero_output = false);
  torch::Tensor forward(const torch::Tensor& z);  // [B, C, N] -> [B, 3, N]

 private:
  Pointwise fc1_{nullptr}, fc2_{nullptr}, fc3_{nullptr}, fc4_{nullptr};
};
TORCH_MODULE(MlpDecoder);

// The skinned generator's pose head: per frame, the max-pooled pose code and the 6D form of the
// starting rotations, through Linear -> ReLU, an LSTM over the window (unless temporal=none) and a
// Linear layer to a 6D correction per joint, which starts at the identity rotation.
class PoseHeadImpl : public torch::nn::Module {
 public:
  explicit PoseHeadImpl(const NetworkOptions& options);
  // code [B, T, width], start [B, T, J, 3, 3] -> local rotations [B, T, J, 3, 3] (start x correction)
  torch::Tensor forward(const torch::Tensor& code, const torch::Tensor& start);

 private:
  NetworkOptions options_;
  torch::nn::Linear in_{nullptr}, out_{nullptr};
  torch::nn::LSTM lstm_{nullptr};
};
TORCH_MODULE(PoseHead);

// What the generator's forward computes, for a skinned generator in parts (empty otherwise).
struct GeneratorOutput {
  torch::Tensor vertices;   // [B, T, N_id, 3] metres, centred per frame for a skinned generator
  torch::Tensor rotations;  // skinned: [B, T, J, 3, 3] local rotations
  torch::Tensor skinned;    // skinned: [B, T, N, 3] the identity's rest posed by them (carry_source:
                            // plus `carried`)
  torch::Tensor carried;    // carry_source: [B, T, N, 3] the pose frame less its estimated rest posed by
                            // the same rotations
  torch::Tensor source_rest;  // carry_source: [B, T, N, 3] that estimate (no gradient)
  torch::Tensor residual;   // skinned: [B, T, N, 3] the decoder's bounded residual
};

struct SkinningRig;  // tstn/network/model/skinning_rig.h

// E_s, E_t and G together: the identity takes the pose window's motion.
class GeneratorImpl : public torch::nn::Module {
 public:
  explicit GeneratorImpl(const NetworkOptions& options);
  // pose [B, T, N, 3] and identity [B, N_id, 3], metres, centred; returns [B, T, N_id, 3] metres.
  // N_id must equal N unless pose_pool=max. A skinned generator takes the identity at rest and
  // returns frames centred on their centroid. Throws tstn::InvalidInput for other shapes, and for
  // a skinned generator whose rig was never set.
  torch::Tensor forward(const torch::Tensor& pose, const torch::Tensor& identity,
                        const torch::Tensor& source_rest = {});
  // carry_source: `source_rest` [B, N, 3], when given, is each window's source at rest (from
  // estimate_source_rest), used for all its frames instead of each frame's own estimate. Ignored
  // by other generators.
  GeneratorOutput forward_parts(const torch::Tensor& pose, const torch::Tensor& identity,
                                const torch::Tensor& source_rest = {});
  // carry_source: the rest of the body that performs `frames` [F, N, 3] (metres), one shape for all
  // of them (fit_shared_rest_shape on at most kSourceRestFrames frames spread evenly), [N, 3]; for a
  // given_source_rest model, refined through the skinning (refine_rest_by_skinning).
  // Throws tstn::InvalidInput for other generators and shapes.
  torch::Tensor estimate_source_rest(const torch::Tensor& frames) const;
  static constexpr std::int64_t kSourceRestFrames = 64;
  // given_source_rest: the refinement through the skinning takes this many of those frames, spread
  // evenly (on the procedural body 8, 16 and 32 frames gave the same rest to 0.01 mm).
  static constexpr std::int64_t kSkinningFitFrames = 16;
  const NetworkOptions& options() const { return options_; }

  // output=skinned: the body's rig, stored in the generator's buffers (and so in checkpoints).
  // Throws tstn::InvalidInput when it does not fit the options or is inconsistent.
  void set_rig(const SkinningRig& rig);
  // The rig held (output=skinned only; throws tstn::InvalidInput otherwise).
  SkinningRig rig() const;

 private:
  // forward_parts in steps: the checks on the inputs' shapes; the encoders and the decoder,
  // [B, T, N_id, 3] (and E_s's features, [B T, W, N or 1]); for a skinned generator, the identity
  // posed from them.
  void check_inputs(const torch::Tensor& pose, const torch::Tensor& identity) const;
  void require_rig() const;  // throws tstn::InvalidInput for a skinned generator whose rig was never set
  std::vector<std::int64_t> rig_parents() const;  // the rig's parents, from their buffer
  torch::Tensor decode(const torch::Tensor& pose, const torch::Tensor& identity, torch::Tensor& features);
  GeneratorOutput skin(const torch::Tensor& pose, const torch::Tensor& identity, const torch::Tensor& features,
                       const torch::Tensor& decoded, const torch::Tensor& given_source_rest);
  // The rotations the pose head starts from, [B T, J, 3, 3], and for carry_source the source's rest
  // [B T, N, 3] (given, or each frame's own).
  torch::Tensor start_rotations(const torch::Tensor& pose_frames, const torch::Tensor& given_source_rest,
                                const std::vector<std::int64_t>& parents, torch::Tensor& source_rest) const;

  NetworkOptions options_;
  PoseHead pose_head_{nullptr};
  torch::Tensor rig_weights_, rig_regressor_, rig_rest_, rig_parents_;
  torch::Tensor rig_shape_basis_;  // carry_source: [3 N, K]
  // carry_source: each vertex's nearest neighbours at rest [N, Q], and 1 where the pair lies on one
  // rigid part (its distance follows the shape, not the pose), else 0.
  torch::Tensor rig_pair_index_, rig_pair_weight_;
  static constexpr int kRigidNeighbours = 8;
  SpatialEncoder spatial_{nullptr};
  SpatialEncoder identity_spatial_{nullptr};  // global_codes: E_s on the identity
  TemporalEncoder temporal_{nullptr};
  Decoder decoder_{nullptr};
  MlpDecoder mlp_decoder_{nullptr};  // decoder = mlp, registered as "decoder"
};
TORCH_MODULE(Generator);

// D: the paper's MLP on the flattened frame (3N -> 512 -> 128 -> 1, ReLU, sigmoid), or a
// vertex-count-independent pooled variant (pointwise 3 -> 64 -> 128, max over vertices, 128 -> 1).
class DiscriminatorImpl : public torch::nn::Module {
 public:
  explicit DiscriminatorImpl(const NetworkOptions& options);
  torch::Tensor forward(const torch::Tensor& frames);  // [B, N, 3] -> [B, 1], probability of real

 private:
  NetworkOptions options_;
  torch::nn::Linear fc1_{nullptr}, fc2_{nullptr}, fc3_{nullptr};
};
TORCH_MODULE(Discriminator);

std::int64_t count_parameters(const torch::nn::Module& module);

}  // namespace tstn::network
