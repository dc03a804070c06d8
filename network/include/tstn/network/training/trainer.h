// Training as the paper does it (docs/design.md, Network, Training): Adam (lr 1e-3, betas 0.9, 0.999) for G and
// D, D and G updated alternately, consecutive-frame windows, a validation pass per epoch. Every
// step's examples and random subsets derive from (seed, step) alone, so a resumed run takes the
// same steps as an uninterrupted one. Checkpoints (module, optimiser, metadata) are written
// atomically and refused with a clear message when they do not match.
#pragma once

#include <array>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>

#include <torch/types.h>

#include "tstn/network/model/checkpoint.h"
#include "tstn/network/model/losses.h"
#include "tstn/network/model/modules.h"
#include "tstn/network/training/training_examples.h"

namespace torch::optim {
class Adam;
}

namespace tstn::network {

class ProcessGroup;  // tstn/network/training/process_group.h

enum class LrSchedule { kConstant, kCosine };

struct TrainOptions {
  int epochs = 10;
  int steps_per_epoch = 100;      // the paper: 10^3 epochs x 10^3 examples
  int batch = 1;                  // windows per step (the paper: one)
  double learning_rate = 1e-3;
  // Beyond the paper (which keeps the rate constant and never clips): a linear warm-up from 0 over
  // `warmup_steps`, then, for kCosine, a cosine decay to learning_rate x final_lr_fraction at the
  // last step (epochs x steps_per_epoch). Both G and D follow it. clip_norm > 0 rescales G's and D's
  // gradients so that each one's global L2 norm is at most clip_norm.
  LrSchedule schedule = LrSchedule::kConstant;
  int warmup_steps = 0;
  double final_lr_fraction = 0.0;
  double clip_norm = 0.0;
  LossWeights weights;            // weight 0 switches a loss (and for adversarial, D) off
  int extrinsic_budget = 2048;    // vertices used exactly by L_ext
  int validation_examples = 64;   // validation windows per epoch (0: none)
  std::uint64_t seed = 1;
  std::string device = "cpu";     // cpu, cuda, cuda:N or auto
  std::string body;               // the data's body model and decimation, kept in checkpoints so
  int decimate = 0;               // that inference can pose the same template
};

std::string to_string(LrSchedule schedule);
LrSchedule parse_schedule(const std::string& name);  // constant or cosine; throws tstn::InvalidInput
// The rate of 0-based step `step` under the options' schedule.
double learning_rate_at(const TrainOptions& options, std::int64_t step);

struct StepLosses {
  double reconstruction = 0, intrinsic = 0, extrinsic = 0, adversarial = 0, discriminator = 0, velocity = 0;
  double generator_total = 0;
  double learning_rate = 0;       // the rate this step used
  double gradient_norm = 0;       // G's gradient norm before clipping (computed only with clip_norm)
};

struct EpochReport {
  int epoch = 0;                  // 1-based
  StepLosses mean;                // over the epoch's steps; learning_rate is the last step's
  double validation_rmsd = -1;    // metres, mean over validation windows and frames; -1 without
  double validation_rec = -1;     // L_rec on the validation windows
  double seconds = 0;
};

class Trainer {
 public:
  // Builds G and D for `network` on the source's template. Throws tstn::InvalidInput for options
  // that do not fit the source (window, vertex count) or an unavailable device.
  Trainer(const NetworkOptions& network, const TrainOptions& options, std::shared_ptr<const ExampleSource> source);
  ~Trainer();
  Trainer(const Trainer&) = delete;
  Trainer& operator=(const Trainer&) = delete;

  // Data parallelism: from here on every step takes this rank's shard of the global batch
  // (windows rank * batch .. rank * batch + batch - 1 of the step, so the ranks' shards are disjoint
  // and together are the windows one process with batch x world_size would take), gradients of D
  // and G are averaged over the ranks before each optimiser step, and the reported losses are the
  // ranks' average. Broadcasts G's and D's parameters from rank 0. Call it after resume() too.
  void set_process_group(std::shared_ptr<ProcessGroup> group);

  // One optimiser step of D (when adversarial) and one of G. Throws tstn::InvalidInput, before
  // either optimiser steps, when a loss is not finite.
  StepLosses step();
  // The mean validation RMSD and L_rec over the first `count` validation windows.
  std::pair<double, double> validate(int count);
  // Runs the remaining epochs, calling `on_step(step_in_epoch)` and `on_epoch(report)`.
  void run(const std::function<void(int, const StepLosses&)>& on_step,
           const std::function<void(const EpochReport&)>& on_epoch);

  // Atomic: a temporary file, then a rename. Throws tstn::IoError when it cannot be written.
  void save(const std::filesystem::path& path) const;
  // Continues from a checkpoint. Throws tstn::ModelError when it is corrupt or its architecture,
  // vertex count or schema differ from this trainer's (naming which).
  void resume(const std::filesystem::path& path);

  std::int64_t steps_taken() const { return step_; }
  int epochs_done() const { return epoch_; }
  Generator generator() const { return generator_; }
  Discriminator discriminator() const { return discriminator_; }
  const NetworkOptions& network() const { return network_; }
  const TrainOptions& options() const { return options_; }
  // A digest (FNV-1a, hex) of every G and D parameter's bytes, to show that ranks hold the same model.
  std::string parameter_checksum() const;

 private:
  // The training checkpoint's checksum (CheckpointInfo::training_checksum): the discriminator's
  // parameters and buffers and both optimisers' Adam state.
  std::string training_checksum() const;
  void require_finite(const char* what, double value) const;
  // step() in three parts: this rank's batch of windows (pose, identity, target), checked finite;
  // D's update on the truth against G's prediction, detached; G's weighted losses (each recorded
  // in `out`) summed.
  // Poses, identities, targets, and the source rests for a given_source_rest model (else undefined).
  std::array<torch::Tensor, 4> next_batch() const;
  void discriminator_step(const torch::Tensor& target, const torch::Tensor& pred, StepLosses& out);
  torch::Tensor generator_loss(const torch::Tensor& pred, const torch::Tensor& target, const torch::Tensor& identity,
                               StepLosses& out);

  NetworkOptions network_;
  TrainOptions options_;
  std::shared_ptr<const ExampleSource> source_;
  torch::Device device_;
  Generator generator_{nullptr};
  Discriminator discriminator_{nullptr};
  std::unique_ptr<torch::optim::Adam> g_optimizer_, d_optimizer_;
  torch::Tensor edges_;
  std::shared_ptr<ProcessGroup> group_;
  std::int64_t step_ = 0;
  int epoch_ = 0;
};

}  // namespace tstn::network
