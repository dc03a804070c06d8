// A training session: what `tstn train` does around the trainer, as a library call, so that a host
// program runs the same sessions without the command line. It resumes from the checkpoint when
// asked, keeps a JSONL log of one line per epoch in step with the checkpoint, writes both
// atomically at the checkpoint cadence, and leaves writing to the leader rank (rank 0) when the
// trainer runs data parallel.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>

#include "tstn/network/training/process_group.h"
#include "tstn/network/training/trainer.h"

namespace tstn::network {

struct TrainingSessionOptions {
  std::filesystem::path checkpoint;   // rewritten atomically at the cadence below
  std::filesystem::path log;          // JSONL; empty: the checkpoint's path + ".jsonl"
  bool resume = false;                // continue from `checkpoint` (same architecture required)
  int checkpoint_every = 1;           // epochs between checkpoints; the last epoch always writes one
  std::filesystem::path export_model; // if set: an inference-only copy of the final model, written last
};

struct TrainingSessionResult {
  int epochs_done = 0;                // in all, including those resumed from
  std::int64_t steps_taken = 0;       // in all
  std::int64_t steps_this_run = 0;
  double seconds = 0;                 // this run's wall time
  bool leader = true;                 // whether this process wrote the checkpoint and the log
  std::filesystem::path log;          // the log's path
};

class TrainingSession {
 public:
  // `group` may be null (one process). Throws tstn::InvalidInput for options it cannot use (no
  // checkpoint path, a cadence below 1) and, when the checkpoint or log folder cannot be written,
  // tstn::IoError, both before any training.
  TrainingSession(Trainer& trainer, TrainingSessionOptions options, std::shared_ptr<ProcessGroup> group = nullptr);

  // Resumes (when asked), joins the group, runs the remaining epochs and exports. on_step gets
  // every step's losses, on_epoch every epoch's report after its checkpoint and log are written.
  TrainingSessionResult run(const std::function<void(const StepLosses&)>& on_step = {},
                            const std::function<void(const EpochReport&)>& on_epoch = {});

  const std::filesystem::path& log_path() const { return options_.log; }
  bool leader() const { return !group_ || group_->rank() == 0; }

 private:
  void write_log() const;
  void write_checkpoint_and_log();

  Trainer& trainer_;
  TrainingSessionOptions options_;
  std::shared_ptr<ProcessGroup> group_;
  std::vector<std::string> log_lines_;
};

// One JSONL line of the training log: the epoch, the optimiser step and the epoch's mean losses,
// validation figures and seconds, each number to 9 significant digits.
std::string epoch_log_line(const EpochReport& report, std::int64_t step);

}  // namespace tstn::network
