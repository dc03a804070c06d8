#include "tstn/network/session/training_session.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "tstn/geometry/core/atomic_file.h"
#include "tstn/geometry/core/error.h"
#include "tstn/geometry/core/internal/read_file.h"
#include "tstn/geometry/core/log.h"
#include "tstn/geometry/core/timing.h"

namespace tstn::network {
namespace {

// To 9 significant digits, as the log has always shown them.
double nine_digits(double x) {
  if (!std::isfinite(x)) return x;
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", x);
  return std::stod(text);
}

// The folder of an output file must exist before training starts, not after its first epoch.
void require_folder(const std::filesystem::path& file, const char* what) {
  const std::filesystem::path folder = file.parent_path();
  std::error_code ec;
  if (!folder.empty() && !std::filesystem::is_directory(folder, ec)) {
    throw IoError(std::string("the folder of the ") + what + " does not exist", {file.string()},
                  "create it first, or choose another path");
  }
}

}  // namespace

std::string epoch_log_line(const EpochReport& r, std::int64_t step) {
  nlohmann::ordered_json j;
  j["epoch"] = r.epoch;
  j["step"] = step;
  j["loss_rec"] = nine_digits(r.mean.reconstruction);
  j["loss_int"] = nine_digits(r.mean.intrinsic);
  j["loss_ext"] = nine_digits(r.mean.extrinsic);
  j["loss_adv"] = nine_digits(r.mean.adversarial);
  j["loss_d"] = nine_digits(r.mean.discriminator);
  if (r.mean.velocity > 0) j["loss_vel"] = nine_digits(r.mean.velocity);
  j["loss_g"] = nine_digits(r.mean.generator_total);
  j["lr"] = nine_digits(r.mean.learning_rate);
  if (r.mean.gradient_norm > 0) j["grad_norm"] = nine_digits(r.mean.gradient_norm);
  j["val_rmsd"] = nine_digits(r.validation_rmsd);
  j["val_rec"] = nine_digits(r.validation_rec);
  j["seconds"] = nine_digits(r.seconds);
  return j.dump();
}

TrainingSession::TrainingSession(Trainer& trainer, TrainingSessionOptions options, std::shared_ptr<ProcessGroup> group)
    : trainer_(trainer), options_(std::move(options)), group_(std::move(group)) {
  if (options_.checkpoint.empty()) throw InvalidInput("a training session needs a checkpoint path");
  if (options_.checkpoint_every < 1) {
    throw InvalidInput("the checkpoint cadence is " + std::to_string(options_.checkpoint_every) + " epochs", {},
                       "write a checkpoint every 1 or more epochs");
  }
  if (options_.log.empty()) options_.log = options_.checkpoint.string() + ".jsonl";
  if (leader()) {
    require_folder(options_.checkpoint, "checkpoint");
    require_folder(options_.log, "log");
    if (!options_.export_model.empty()) require_folder(options_.export_model, "exported model");
  }
}

void TrainingSession::write_log() const {
  std::string text;
  for (const auto& line : log_lines_) text += line + "\n";
  geometry::write_file_atomically(options_.log, [&text](std::ostream& s) { s << text; });
}

// The log first: a process killed between the two leaves a log one epoch ahead of the checkpoint,
// which a resume trims, and never a checkpoint whose epoch the log lacks.
void TrainingSession::write_checkpoint_and_log() {
  write_log();
  trainer_.save(options_.checkpoint);
}

TrainingSessionResult TrainingSession::run(const std::function<void(const StepLosses&)>& on_step,
                                           const std::function<void(const EpochReport&)>& on_epoch) {
  if (options_.resume) {
    trainer_.resume(options_.checkpoint);
    // Keep the log of the epochs the checkpoint contains, and no more.
    // A log that is there must be a regular file: a FIFO hung the resume (issue 29, defect 10).
    std::error_code ec;
    std::istringstream in(std::filesystem::exists(std::filesystem::symlink_status(options_.log, ec))
                              ? geometry::internal::read_file(options_.log)
                              : std::string());
    std::string line;
    while (static_cast<int>(log_lines_.size()) < trainer_.epochs_done() && std::getline(in, line)) {
      log_lines_.push_back(line);
    }
    log::info("resumed ", options_.checkpoint.string(), " after epoch ", trainer_.epochs_done(), " (step ",
              trainer_.steps_taken(), ")");
  }
  if (group_) trainer_.set_process_group(group_);  // after resume: every rank starts from rank 0's parameters

  TrainingSessionResult result;
  result.leader = leader();
  result.log = options_.log;
  const std::int64_t steps_before = trainer_.steps_taken();
  const auto started = std::chrono::steady_clock::now();
  const int last_epoch = trainer_.options().epochs;
  trainer_.run([&](int, const StepLosses& l) { if (on_step) on_step(l); },
               [&](const EpochReport& r) {
                 if (leader()) {
                   log_lines_.push_back(epoch_log_line(r, trainer_.steps_taken()));
                   if (r.epoch % options_.checkpoint_every == 0 || r.epoch == last_epoch) {
                     write_checkpoint_and_log();
                   } else {
                     write_log();  // ahead of the checkpoint until the next one; a resume trims it
                   }
                   log::info("epoch ", r.epoch, ": L_rec ", r.mean.reconstruction, ", val RMSD ", r.validation_rmsd,
                             " m, ", r.seconds, " s");
                 }
                 if (on_epoch) on_epoch(r);
               });
  result.seconds = geometry::seconds_since(started);
  result.steps_this_run = trainer_.steps_taken() - steps_before;
  result.steps_taken = trainer_.steps_taken();
  result.epochs_done = trainer_.epochs_done();
  if (group_) group_->barrier();  // nobody leaves before every rank is done with the group
  if (leader() && !options_.export_model.empty()) {
    save_model(load_model(options_.checkpoint), options_.export_model);
  }
  return result;
}

}  // namespace tstn::network
