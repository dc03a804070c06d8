#include "tstn/network/inference/inference.h"

#include <torch/torch.h>

#include <algorithm>
#include <cmath>

#include "tstn/geometry/core/error.h"
#include "tstn/network/model/device.h"
#include "tstn/network/model/tensor_convert.h"

namespace tstn::network {

int windows_per_batch(const NetworkOptions& network, std::int64_t identity_vertices, const InferenceOptions& options) {
  if (options.windows_per_batch > 0) return options.windows_per_batch;
  if (select_device(options.device).is_cpu()) return 1;
  const std::int64_t per_window =
      std::max<std::int64_t>(1, std::int64_t{network.window} * identity_vertices *
                                    std::max(network.decoder_channels(), network.width));
  return static_cast<int>(std::clamp<std::int64_t>(kBatchActivationBudget / per_window, 1, 16));
}

double default_smoothing(const NetworkOptions& network, SourceRestEstimate source_rest) {
  return network.carry_source && source_rest == SourceRestEstimate::kSequence ? 0.0 : kFrameModelSmoothing;
}

namespace {

void check_smoothing(double sigma) {
  if (!(sigma >= 0.0) || !std::isfinite(sigma)) {
    throw InvalidInput("smoothing must be 0 or more frames, not " + std::to_string(sigma));
  }
}

}  // namespace

torch::Tensor smooth_correction(const torch::Tensor& out, const torch::Tensor& pose, double sigma) {
  check_smoothing(sigma);
  // Below 0.05 frames a neighbour's weight is under e^-200: no smoothing at all, and sigma^2 of
  // 1e-300 would underflow to 0 and make the own frame's weight 0/0 (issue 29, defect 22).
  if (sigma < 0.05) return out;
  const torch::Tensor correction = out - pose;  // [F, N, 3]
  const int64_t F = correction.size(0);
  // In double before the cast: 3 sigma of 1e308 is no int64.
  const int64_t radius = static_cast<int64_t>(std::min<double>(static_cast<double>(F - 1), std::ceil(3.0 * sigma)));
  torch::Tensor sum = torch::zeros_like(correction);
  torch::Tensor total = torch::zeros({F, 1, 1}, correction.options());
  for (int64_t k = -radius; k <= radius; ++k) {
    const float w = static_cast<float>(std::exp(-0.5 * static_cast<double>(k * k) / (sigma * sigma)));
    // Frame t takes frame t + k where that exists (never an empty range: |k| < F).
    const int64_t first = std::max<int64_t>(0, -k), last = std::min<int64_t>(F, F - k);
    sum.slice(0, first, last).add_(correction.slice(0, first + k, last + k), w);
    total.slice(0, first, last).add_(w);
  }
  return pose + sum / total;
}

namespace {

// The checks on transfer_sequence's inputs and options (its header says which); returns the stride.
int checked_stride(const NetworkOptions& o, const geometry::Vertices& identity, const geometry::MeshSequence& motion,
                   const InferenceOptions& options, const geometry::Faces* template_faces) {
  const int T = o.window;
  if (motion.num_frames() == 0) throw InvalidInput("the motion has no frames");
  if (o.num_vertices > 0 && o.pose_pool == PosePool::kNone && motion.num_vertices() != o.num_vertices) {
    throw InvalidInput("the motion has " + std::to_string(motion.num_vertices()) + " vertices but the model's template has " +
                       std::to_string(o.num_vertices), {}, "the motion must have the template's connectivity");
  }
  if (o.pose_pool == PosePool::kNone && identity.rows() != motion.num_vertices()) {
    throw InvalidInput("the identity has " + std::to_string(identity.rows()) + " vertices and the motion " +
                       std::to_string(motion.num_vertices()), {}, "both need the template's connectivity");
  }
  if (template_faces && (motion.F.rows() != template_faces->rows() || motion.F != *template_faces)) {
    throw InvalidInput("the motion's faces differ from the model's template (" + std::to_string(motion.F.rows()) +
                       " and " + std::to_string(template_faces->rows()) + " triangles)", {},
                       "the motion must have the template's connectivity");
  }
  check_smoothing(options.smoothing);
  if (o.carry_source && options.given_source_rest.size() > 0) {
    if (options.given_source_rest.rows() != motion.num_vertices() || options.given_source_rest.cols() != 3) {
      throw InvalidInput("the source rest has " + std::to_string(options.given_source_rest.rows()) +
                             " vertices and the motion " + std::to_string(motion.num_vertices()), {},
                         "give the source's rest in the motion's topology, or none to estimate it");
    }
    if (!options.given_source_rest.allFinite()) throw InvalidInput("the source rest has NaN or infinite coordinates");
  }
  if (options.smoothing != 0.0 && identity.rows() != motion.num_vertices()) {
    throw InvalidInput("smoothing needs the identity to have the motion's vertices (it has " +
                           std::to_string(identity.rows()) + ", the motion " + std::to_string(motion.num_vertices()) + ")",
                       {}, "leave smoothing at 0 for an identity of another topology");
  }
  const int stride = options.stride > 0 ? options.stride : std::max(1, T / 2);
  // A stride beyond the window leaves frames that no window covers (issue 29, defect 22: NaN frames).
  if (stride > T) {
    throw InvalidInput("the stride is " + std::to_string(stride) + " frames, more than the model's window of " +
                           std::to_string(T) + ", so frames between windows would have no prediction",
                       {}, "give a stride from 1 to " + std::to_string(T) + ", or 0 for half the window");
  }
  return stride;
}

}  // namespace

geometry::MeshSequence transfer_sequence(Generator generator, const geometry::Vertices& identity,
                                         const geometry::MeshSequence& motion, const InferenceOptions& options,
                                         const geometry::Faces* template_faces) {
  const NetworkOptions& o = generator->options();
  const int T = o.window;
  const int64_t F = motion.num_frames();
  const int stride = checked_stride(o, identity, motion, options, template_faces);
  const torch::Device device = select_device(options.device);
  torch::NoGradGuard no_grad;
  generator->eval();

  // Frames, padded with the last one up to a whole window.
  torch::Tensor frames = to_tensor(motion, torch::kFloat32);  // [F, N, 3]
  const torch::Tensor centroids = frames.mean(1, true);       // [F, 1, 3]
  frames = frames - centroids;
  if (F < T) frames = torch::cat({frames, frames.slice(0, F - 1, F).expand({T - F, frames.size(1), 3})});
  const int64_t padded = frames.size(0);
  const torch::Tensor id_uncentred = to_tensor(identity, torch::kFloat32);
  const torch::Tensor id_centroid = id_uncentred.mean(0, true);  // [1, 3]
  const torch::Tensor id = (id_uncentred - id_centroid).unsqueeze(0).to(device);

  std::vector<int64_t> starts;
  for (int64_t s = 0; s + T <= padded; s += stride) starts.push_back(s);
  if (starts.back() + T < padded) starts.push_back(padded - T);

  // sin^2 weights, never zero, largest mid-window: each frame leans on the windows where it sits
  // in the middle, and a frame's weight changes smoothly from one window to the next.
  std::vector<float> w(static_cast<std::size_t>(T));
  for (int k = 0; k < T; ++k) w[static_cast<std::size_t>(k)] = static_cast<float>(std::pow(std::sin(M_PI * (k + 0.5) / T), 2));
  const torch::Tensor weights = torch::tensor(w).reshape({T, 1, 1});
  const int64_t Nid = identity.rows();
  torch::Tensor sum = torch::zeros({padded, Nid, 3});
  torch::Tensor total = torch::zeros({padded, 1, 1});
  const int per_batch = windows_per_batch(o, Nid, options);
  torch::Tensor source_rest;  // [N, 3], or undefined: each frame's own
  if (o.carry_source && options.given_source_rest.size() > 0) {
    source_rest = to_tensor(options.given_source_rest, torch::kFloat32);
  } else if (o.carry_source && options.source_rest == SourceRestEstimate::kSequence) {
    // On the CPU: the estimate moves only the frames it picks to the model's device.
    source_rest = generator->estimate_source_rest(frames.slice(0, 0, F));
  }
  for (std::size_t b = 0; b < starts.size(); b += static_cast<std::size_t>(per_batch)) {
    std::vector<torch::Tensor> batch;
    const std::size_t end = std::min(starts.size(), b + static_cast<std::size_t>(per_batch));
    for (std::size_t k = b; k < end; ++k) batch.push_back(frames.slice(0, starts[k], starts[k] + T));
    const auto pose = torch::stack(batch).to(device);
    const auto rest = source_rest.defined() ? source_rest.unsqueeze(0).expand({pose.size(0), -1, 3}) : source_rest;
    const auto pred = generator->forward(pose, id.expand({pose.size(0), Nid, 3}), rest).to(torch::kCPU);
    for (std::size_t k = b; k < end; ++k) {
      const auto s = starts[k];
      sum.slice(0, s, s + T) += pred[static_cast<int64_t>(k - b)] * weights;
      total.slice(0, s, s + T) += weights;
    }
    if (options.progress) options.progress(end, starts.size());
  }
  const torch::Tensor blended = (sum / total).slice(0, 0, F);
  torch::Tensor out = smooth_correction(blended, frames.slice(0, 0, F), options.smoothing) + centroids;
  if (source_rest.defined()) {
    // Placed as deformation transfer places its result: the source's centroid moved by what the
    // identity's rest centroid lies from the source's rest's, so that a taller identity stands on
    // the floor the source stands on instead of sinking into it. An estimated rest lies in the
    // template's frame, as the body's rest that deformation transfer takes by default does.
    out = out + (id_centroid - source_rest.to(torch::kCPU, torch::kFloat32).mean(0, true)).unsqueeze(0);
  }
  geometry::MeshSequence result;
  result.fps = motion.fps;
  result.F = o.pose_pool == PosePool::kNone ? motion.F : geometry::Faces();
  result.frames = to_frames(out);
  return result;
}

}  // namespace tstn::network
