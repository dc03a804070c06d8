// tstn train: trains the network on a dataset folder, with checkpoints, resume and a JSONL log.
#include <torch/torch.h>

#include <fstream>
#include <sstream>

#include "cli.h"
#include "command.h"
#include "progress.h"
#include "tstn/error.h"
#include "tstn/geometry/atomic_file.h"
#include "tstn/log.h"
#include "tstn/network/dataset_examples.h"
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
      ("device", po::value<std::string>()->default_value("cpu"), "cpu, cuda, cuda:N or auto");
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
  const std::size_t total = static_cast<std::size_t>(train.epochs) * static_cast<std::size_t>(train.steps_per_epoch);
  Progress progress(context.err, "train", Progress::stderr_is_terminal(), log::level() > log::Level::kInfo);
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
        trainer.save(out);
        log_lines.push_back(epoch_json(r, trainer.steps_taken()));
        std::string text;
        for (const auto& l : log_lines) text += l + "\n";
        geometry::write_file_atomically(log_path, [&text](std::ostream& s) { s << text; });
        log::info("epoch ", r.epoch, ": L_rec ", r.mean.reconstruction, ", val RMSD ", r.validation_rmsd, " m, ",
                  r.seconds, " s");
      });
  progress.finish();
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
