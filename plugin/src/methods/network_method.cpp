// The network behind TransferMethod: the only plugin translation unit with libtorch.
#include <chrono>

#include <torch/torch.h>

#include "tstn/geometry/core/error.h"
#include "tstn/methods/default_model.h"
#include "network_method.h"
#include "tstn/network/inference/inference.h"
#include "tstn/network/model/checkpoint.h"
#include "tstn/network/model/runtime.h"

namespace tstn::internal {
namespace {

class NetworkMethod final : public TransferMethod {
 public:
  NetworkMethod(bool single_frame, const MethodOptions& options)
      : TransferMethod(single_frame ? "npt" : "tstn"), single_frame_(single_frame), options_(options) {}

 protected:
  void do_prepare() override {
    std::filesystem::path path = options_.model;
    if (path.empty() && !single_frame_) path = default_model_path();
    if (path.empty()) {
      throw InvalidInput(name() + " needs a model file", {},
                         single_frame_ ? "train one with tstn train --window 1 --temporal none and pass npt:FILE.pt"
                                       : "pass tstn:FILE.pt, set TSTN_MODEL, or install the shipped model");
    }
    model_ = network::load_model(path, options_.device);
    const auto& o = model_.info.network;
    if (single_frame_ && (o.window != 1 || o.temporal != network::Temporal::kNone)) {
      throw ModelError("npt is the single-frame baseline, but this model has window " + std::to_string(o.window) +
                           " and temporal=" + network::to_string(o.temporal),
                       {path.string()}, "use tstn:" + path.string() + ", or train with --window 1 --temporal none");
    }
    path_ = path;
  }

  // A skinned model poses the identity's own rest: it must be at rest.
  bool needs_rest_identity() const override {
    return prepared() && model_.info.network.output == network::OutputKind::kSkinned;
  }

  // A carry-source model trained on the source's true rest (given_source_rest) takes it where it is
  // known instead of estimating it; the others ignore it. Before prepare() loads the model: whether
  // one could.
  bool uses_source_rest() const override {
    if (options_.estimate_source_rest || options_.per_frame_rest) return false;
    return !prepared() || (model_.info.network.carry_source && model_.info.network.given_source_rest);
  }

  bool accepts_other_topology() const override {
    return prepared() && model_.info.network.pose_pool == network::PosePool::kMax;
  }

  geometry::MeshSequence do_transfer(const geometry::Mesh& identity, const geometry::MeshSequence& motion,
                                     TransferTimings& timings) override {
    const auto start = std::chrono::steady_clock::now();
    network::InferenceOptions inference;
    inference.stride = options_.stride;
    inference.device = options_.device;
    if (options_.per_frame_rest) inference.source_rest = network::SourceRestEstimate::kFrame;
    const auto& o = model_.info.network;
    if (options_.per_frame_rest && o.given_source_rest) {
      throw InvalidInput("the model " + path_.string() + " was trained on the source's true rest, so each frame's "
                             "pair-distance estimate (--per-frame-rest) is not what it knows",
                         {}, "leave out --per-frame-rest: it takes the source's rest, or fits it from the motion");
    }
    // Only a model trained on the true rest takes it (else it estimates it through the skinning):
    // one trained on the pair-distance estimate makes up for that estimate's bias, and was 2.8
    // times further from the truth when handed the true rest (docs/results.md, "The source's rest").
    if (uses_source_rest() && source_rest()) inference.given_source_rest = source_rest()->V;
    inference.progress = [this](std::size_t done, std::size_t total) { report_progress(done, total); };
    // Smoothing is per vertex: an identity of another topology (a pooled model's) gets none unless asked.
    inference.smoothing = options_.smoothing.value_or(
        identity.V.rows() == motion.num_vertices() ? network::default_smoothing(o, inference.source_rest) : 0.0);
    // Issue 31: meshes made on another body (the default procedural resolution, say) were refused
    // without the body the model wants.
    if (o.num_vertices > 0 && o.pose_pool == network::PosePool::kNone) {
      const bool motion_differs = motion.num_vertices() != o.num_vertices;
      if (motion_differs || identity.V.rows() != o.num_vertices) {
        const std::string body = "--body " + model_.info.body +
                                 (model_.info.decimate > 0 ? " --decimate " + std::to_string(model_.info.decimate) : "");
        throw InvalidInput(std::string(motion_differs ? "the motion" : "the identity") + " has " +
                               std::to_string(motion_differs ? motion.num_vertices() : identity.V.rows()) +
                               " vertices, but the model " + path_.string() + " was trained on a template of " +
                               std::to_string(o.num_vertices) + " (" + body + ")",
                           {},
                           "make the identity and the motion on that body (tstn body and tstn animate with " + body +
                               "), give the motion as a clip or BVH file to pose it on the model's body, or use "
                               "--method dt, which takes any body");
      }
    }
    geometry::MeshSequence out;
    try {
      out = network::transfer_sequence(model_.generator, identity.V, motion, inference, &model_.faces);
    } catch (const InvalidInput& e) {
      throw InvalidInput(e.reason() + " (model " + path_.string() + ")", e.where(), e.hint());
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    timings.frame_seconds.assign(static_cast<std::size_t>(out.num_frames()),
                                 seconds / static_cast<double>(std::max<Eigen::Index>(1, out.num_frames())));
    return out;
  }

 private:
  bool single_frame_;
  MethodOptions options_;
  network::LoadedModel model_;
  std::filesystem::path path_;
};

}  // namespace

TransferMethod::Ptr make_network_method(bool single_frame, const MethodOptions& options) {
  return std::make_unique<NetworkMethod>(single_frame, options);
}

}  // namespace tstn::internal

namespace tstn {

ModelBody model_body(const std::string& checkpoint) {
  const network::CheckpointInfo info = network::load_model(checkpoint).info;
  return {info.body, info.decimate};
}

int configure_network_runtime(int threads) { return network::configure_cpu_runtime(threads); }

}  // namespace tstn
