// tstn train: trains the network on a dataset folder, with checkpoints, resume and a JSONL log.
#include <torch/torch.h>

#include <fstream>
#include <sstream>

#include <chrono>

#include "cli.h"
#include "launcher.h"
#include "command.h"
#include "progress.h"
#include "tstn/error.h"
#include "tstn/geometry/atomic_file.h"
#include "tstn/log.h"
#include "tstn/network/dataset_examples.h"
#include "tstn/network/distributed.h"
#include "tstn/network/runtime.h"
#include "tstn/network/trainer.h"

namespace tstn::cli {
namespace {

void describe(po::options_description& options, po::positional_options_description&) {
  options.add_options()
      ("data", po::value<std::string>()->required(), "dataset folder (tstn generate)")
      ("out,o", po::value<std::string>()->required(), "checkpoint file, rewritten atomically after every epoch")
      ("resume", "continue from --out (the same options are required)")
      ("export", po::value<std::string>(), "also write an inference-only copy of the final model here (to ship)")
      ("log", po::value<std::string>(), "JSONL log of every epoch (default: the checkpoint's name + .jsonl)")
      ("epochs", po::value<int>()->default_value(10), "epochs")
      ("steps", po::value<int>()->default_value(100), "optimiser steps per epoch")
      ("batch", po::value<int>()->default_value(1), "windows per step")
      ("window", po::value<int>()->default_value(4), "T, consecutive frames per window (1 to 8)")
      ("stride", po::value<int>()->default_value(1), "frames between training window starts")
      ("width", po::value<int>()->default_value(1024), "decoder bottleneck width (1024 in the paper)")
      ("temporal", po::value<std::string>()->default_value("global"), "global, pointwise or none")
      ("pose-pool", po::value<std::string>()->default_value("none"), "none or max")
      ("global-hidden", po::value<int>()->default_value(1024), "E_t global: first layer size")
      ("lstm-hidden", po::value<int>()->default_value(256), "E_t global: LSTM size")
      ("lstm-layers", po::value<int>()->default_value(3), "E_t global: LSTM layers")
      ("pooled-discriminator", "a vertex-count-independent discriminator")
      ("lr", po::value<double>()->default_value(1e-3), "Adam learning rate, for G and D")
      ("w-rec", po::value<double>()->default_value(1.0), "weight of L_rec (0: off)")
      ("w-int", po::value<double>()->default_value(1.0), "weight of L_int (0: off)")
      ("w-ext", po::value<double>()->default_value(1.0), "weight of L_ext (0: off)")
      ("w-adv", po::value<double>()->default_value(1.0), "weight of L_adv (0: off, and D is not trained)")
      ("ext-budget", po::value<int>()->default_value(2048), "vertices L_ext uses exactly; a random subset above")
      ("validation", po::value<int>()->default_value(64), "validation windows per epoch")
      ("rest-identity", "show identities at rest instead of in another frame's pose")
      ("seed", po::value<std::uint64_t>()->default_value(1), "seed of initialisation and sampling")
      ("threads", po::value<int>()->default_value(0), "intra-op threads (0: all cores)")
      ("device", po::value<std::string>()->default_value("cpu"), "cpu, cuda, cuda:N or auto")
      ("nproc", po::value<int>()->default_value(0), "data parallel: start this many local ranks (a launcher)")
      ("world-size", po::value<int>()->default_value(1), "data parallel: ranks in all, on every machine")
      ("rank", po::value<int>()->default_value(0), "data parallel: this process's rank (0 writes checkpoints and logs)")
      ("master-addr", po::value<std::string>()->default_value("127.0.0.1"), "data parallel: rank 0's address (TCPStore)")
      ("master-port", po::value<int>()->default_value(29500), "data parallel: rank 0's port (TCPStore)")
      ("rendezvous", po::value<std::string>(), "data parallel: file:PATH for a FileStore instead of TCP")
      ("timeout", po::value<double>()->default_value(300.0), "data parallel: seconds before a missing rank ends the run");
}

// A digest of every G and D parameter's bytes (FNV-1a), to show that the ranks hold the same model.
std::string parameter_checksum(const network::Trainer& trainer) {
  std::uint64_t h = 1469598103934665603ull;
  auto add = [&h](const torch::Tensor& t) {
    const auto c = t.detach().to(torch::kCPU).contiguous();
    const auto* bytes = static_cast<const unsigned char*>(c.data_ptr());
    for (std::int64_t i = 0; i < c.nbytes(); ++i) h = (h ^ bytes[i]) * 1099511628211ull;
  };
  for (const auto& p : trainer.generator()->parameters()) add(p);
  for (const auto& p : trainer.discriminator()->parameters()) add(p);
  std::ostringstream s;
  s << std::hex << h;
  return s.str();
}

std::string epoch_json(const network::EpochReport& r, std::int64_t step) {
  std::ostringstream s;
  s.precision(9);
  s << "{\"epoch\": " << r.epoch << ", \"step\": " << step << ", \"loss_rec\": " << r.mean.reconstruction
    << ", \"loss_int\": " << r.mean.intrinsic << ", \"loss_ext\": " << r.mean.extrinsic
    << ", \"loss_adv\": " << r.mean.adversarial << ", \"loss_d\": " << r.mean.discriminator
    << ", \"loss_g\": " << r.mean.generator_total << ", \"val_rmsd\": " << r.validation_rmsd
    << ", \"val_rec\": " << r.validation_rec << ", \"seconds\": " << r.seconds << "}";
  return s.str();
}

int run(const po::variables_map& vm, CommandContext& context) {
  if (const int nproc = vm["nproc"].as<int>(); nproc > 0) {
    if (vm["world-size"].as<int>() != 1 || vm["rank"].as<int>() != 0 || vm.count("rendezvous")) {
      throw po::error("--nproc starts its own ranks: leave out --world-size, --rank and --rendezvous");
    }
    std::vector<std::string> args;
    for (std::size_t i = 0; i < context.args.size(); ++i) {
      if (context.args[i] == "--nproc") {
        ++i;
      } else if (context.args[i].rfind("--nproc=", 0) != 0) {
        args.push_back(context.args[i]);
      }
    }
    args.insert(args.begin(), "train");
    return launch_local_workers(nproc, args, context.err);
  }
  const int threads = vm["threads"].as<int>();
  if (threads < 0) throw po::invalid_option_value("--threads (0 or more)");
  network::configure_cpu_runtime(threads);

  network::DatasetExampleOptions data;
  data.window = vm["window"].as<int>();
  data.stride = vm["stride"].as<int>();
  data.rest_identity = vm.count("rest-identity") > 0;
  data.seed = vm["seed"].as<std::uint64_t>();
  auto examples = std::make_shared<network::DatasetExamples>(vm["data"].as<std::string>(), data);

  network::NetworkOptions net;
  net.num_vertices = static_cast<int>(examples->num_vertices());
  net.window = data.window;
  net.width = vm["width"].as<int>();
  net.temporal = network::parse_temporal(vm["temporal"].as<std::string>());
  net.pose_pool = network::parse_pose_pool(vm["pose-pool"].as<std::string>());
  net.global_hidden = vm["global-hidden"].as<int>();
  net.lstm_hidden = vm["lstm-hidden"].as<int>();
  net.lstm_layers = vm["lstm-layers"].as<int>();
  net.pooled_discriminator = vm.count("pooled-discriminator") > 0;

  network::TrainOptions train;
  train.epochs = vm["epochs"].as<int>();
  train.steps_per_epoch = vm["steps"].as<int>();
  train.batch = vm["batch"].as<int>();
  train.learning_rate = vm["lr"].as<double>();
  train.weights = {vm["w-rec"].as<double>(), vm["w-int"].as<double>(), vm["w-ext"].as<double>(), vm["w-adv"].as<double>()};
  train.extrinsic_budget = vm["ext-budget"].as<int>();
  train.validation_examples = vm["validation"].as<int>();
  train.seed = data.seed;
  train.device = vm["device"].as<std::string>();
  train.body = examples->reader().spec().body;
  train.decimate = examples->reader().spec().decimate;

  const std::filesystem::path out = vm["out"].as<std::string>();
  const std::filesystem::path log_path = vm.count("log") ? std::filesystem::path(vm["log"].as<std::string>())
                                                         : std::filesystem::path(out.string() + ".jsonl");
  network::DistributedOptions dist;
  dist.world_size = vm["world-size"].as<int>();
  dist.rank = vm["rank"].as<int>();
  dist.master_addr = vm["master-addr"].as<std::string>();
  dist.master_port = vm["master-port"].as<int>();
  if (vm.count("rendezvous")) dist.rendezvous = vm["rendezvous"].as<std::string>();
  dist.timeout_seconds = vm["timeout"].as<double>();
  const bool leader = dist.rank == 0;  // writes checkpoints, logs and the progress bar
  network::Trainer trainer(net, train, examples);
  std::vector<std::string> log_lines;
  if (vm.count("resume")) {
    trainer.resume(out);
    // Keep the log of the epochs the checkpoint contains.
    std::ifstream in(log_path);
    std::string line;
    while (std::getline(in, line) && static_cast<int>(log_lines.size()) < trainer.epochs_done()) log_lines.push_back(line);
    log::info("resumed ", out.string(), " after epoch ", trainer.epochs_done(), " (step ", trainer.steps_taken(), ")");
  }
  std::shared_ptr<network::ProcessGroup> group;
  if (dist.world_size > 1) {
    group = std::make_shared<network::ProcessGroup>(dist);
    trainer.set_process_group(group);  // after resume: every rank starts from rank 0's parameters
    log::info("rank ", dist.rank, " of ", dist.world_size, " joined; global batch ", dist.world_size * train.batch);
  } else if (dist.rank != 0) {
    throw po::error("--rank " + std::to_string(dist.rank) + " needs --world-size above it");
  }
  const auto steps_before = trainer.steps_taken();
  const auto started = std::chrono::steady_clock::now();
  const std::size_t total = static_cast<std::size_t>(train.epochs) * static_cast<std::size_t>(train.steps_per_epoch);
  Progress progress(context.err, "train", Progress::stderr_is_terminal(), !leader || log::level() > log::Level::kInfo);
  double running = 0;
  trainer.run(
      [&](int, const network::StepLosses& l) {
        running = running == 0 ? l.generator_total : 0.98 * running + 0.02 * l.generator_total;
        std::ostringstream note;
        note.precision(4);
        note << "loss " << running;
        progress.update(static_cast<std::size_t>(trainer.steps_taken()), total, note.str());
      },
      [&](const network::EpochReport& r) {
        if (!leader) return;
        trainer.save(out);
        log_lines.push_back(epoch_json(r, trainer.steps_taken()));
        std::string text;
        for (const auto& l : log_lines) text += l + "\n";
        geometry::write_file_atomically(log_path, [&text](std::ostream& s) { s << text; });
        log::info("epoch ", r.epoch, ": L_rec ", r.mean.reconstruction, ", val RMSD ", r.validation_rmsd, " m, ",
                  r.seconds, " s");
      });
  progress.finish();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  const auto steps = trainer.steps_taken() - steps_before;
  std::ostringstream figures;
  figures.precision(4);
  figures << "rank " << dist.rank << ": " << (seconds > 0 ? static_cast<double>(steps) / seconds : 0.0) << " steps/s";
  if (group) {
    figures << ", allreduce " << (steps > 0 ? 1e3 * group->allreduce_seconds() / static_cast<double>(steps) : 0.0)
            << " ms/step in " << group->allreduce_calls() << " bucketed calls, parameter checksum "
            << parameter_checksum(trainer);
  }
  if (group || log::level() <= log::Level::kInfo) context.out << figures.str() << "\n";
  if (group) group->barrier();  // nobody leaves before every rank is done with the group
  if (!leader) return kSuccess;
  if (vm.count("export")) {
    network::save_model(network::load_model(out), vm["export"].as<std::string>());
    context.out << "exported " << vm["export"].as<std::string>() << "\n";
  }
  context.out << "trained " << out.string() << ": " << trainer.epochs_done() << " epochs, " << trainer.steps_taken()
              << " steps; log " << log_path.string() << "\n";
  return kSuccess;
}

}  // namespace

Command train_command() {
  return {"train", "train the network on a dataset", describe, run,
          "--data DIR --out MODEL.pt [--epochs N --steps N --width W --temporal global|pointwise|none]"};
}

}  // namespace tstn::cli
