// tstn train: trains the network on a dataset folder, with checkpoints, resume and a JSONL log.
#include <cmath>
#include <sstream>

#include "cli.h"
#include "input.h"
#include "launcher.h"
#include "command.h"
#include "progress.h"
#include "tstn/geometry/core/error.h"
#include "tstn/geometry/core/log.h"
#include "tstn/network/dataset/body_rig.h"
#include "tstn/network/dataset/dataset_examples.h"
#include "tstn/network/distributed/distributed.h"
#include "tstn/network/model/runtime.h"
#include "tstn/network/session/training_session.h"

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
      ("global-codes", "beyond the paper: the decoder also takes the identity's features, global max-pooled codes of "
                       "the pose and the identity, and the pose's coordinates")
      ("decoder", po::value<std::string>()->default_value("spadain"), "spadain (the paper's) or mlp")
      ("output", po::value<std::string>()->default_value("absolute"),
       "absolute (the paper's), displacement (added to the pose frame) or skinned (the identity's rest posed by "
       "predicted joint rotations through the body's skinning, plus a bounded residual; needs --rest-identity)")
      ("residual-bound", po::value<double>()->default_value(0.03, "0.03"), "skinned: the largest residual per coordinate, metres")
      ("no-pose-estimate", "skinned: start from the identity rotation instead of the per-part Kabsch estimate")
      ("carry-source", "skinned: carry the source's own motion (its soft tissue, its timing); the rotations pose only the difference between the identity and the source's estimated rest")
      ("given-rest", "carry-source: train on the dataset's source rest instead of its estimate; the model then takes "
       "the source's rest wherever it is known (a dataset's, --source-rest, a motion posed on --body), and elsewhere "
       "refines its estimate by fitting the body's skinning to the motion")
      ("global-hidden", po::value<int>()->default_value(1024), "E_t global: first layer size")
      ("lstm-hidden", po::value<int>()->default_value(256), "E_t global: LSTM size")
      ("lstm-layers", po::value<int>()->default_value(3), "E_t global: LSTM layers")
      ("pooled-discriminator", "a vertex-count-independent discriminator")
      ("lr", po::value<double>()->default_value(1e-3), "Adam learning rate, for G and D")
      ("schedule", po::value<std::string>()->default_value("constant"),
       "constant (the paper's) or cosine: decay to --final-lr x --lr at the last step")
      ("warmup", po::value<int>()->default_value(0), "steps of linear learning-rate warm-up from 0")
      ("final-lr", po::value<double>()->default_value(0.0), "cosine: the last step's rate as a fraction of --lr")
      ("clip", po::value<double>()->default_value(0.0), "clip G's and D's gradient norms to this (0: off)")
      ("w-rec", po::value<double>()->default_value(1.0), "weight of L_rec (0: off)")
      ("w-int", po::value<double>()->default_value(1.0), "weight of L_int (0: off)")
      ("w-ext", po::value<double>()->default_value(1.0), "weight of L_ext (0: off)")
      ("w-adv", po::value<double>()->default_value(1.0), "weight of L_adv (0: off, and D is not trained)")
      ("w-vel", po::value<double>()->default_value(0.0),
       "beyond the paper: weight of L_vel, the squared error of consecutive frames' vertex velocities (0: off)")
      ("ext-budget", po::value<int>()->default_value(2048), "vertices L_ext uses exactly; a random subset above")
      ("validation", po::value<int>()->default_value(64), "validation windows per epoch")
      ("selection-subjects", po::value<std::string>(),
       "model selection without Val: training motions of these subjects (SUBJECT_TRIAL names, e.g. 7) "
       "leave training and are the windows validated each epoch")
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

// --nproc W: this command again as W local ranks (the launcher), without --nproc.
int launch(int nproc, const po::variables_map& vm, CommandContext& context) {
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

network::NetworkOptions network_options(const po::variables_map& vm, int num_vertices, int num_joints) {
  network::NetworkOptions net;
  net.num_vertices = num_vertices;
  net.window = vm["window"].as<int>();
  net.width = vm["width"].as<int>();
  net.temporal = network::parse_temporal(vm["temporal"].as<std::string>());
  net.pose_pool = network::parse_pose_pool(vm["pose-pool"].as<std::string>());
  net.global_hidden = vm["global-hidden"].as<int>();
  net.lstm_hidden = vm["lstm-hidden"].as<int>();
  net.lstm_layers = vm["lstm-layers"].as<int>();
  net.pooled_discriminator = vm.count("pooled-discriminator") > 0;
  net.global_codes = vm.count("global-codes") > 0;
  net.decoder = network::parse_decoder(vm["decoder"].as<std::string>());
  net.output = network::parse_output(vm["output"].as<std::string>());
  if (net.output == network::OutputKind::kSkinned) {
    net.num_joints = num_joints;
    net.residual_bound = vm["residual-bound"].as<double>();
    net.pose_estimate = vm.count("no-pose-estimate") == 0;
    net.carry_source = vm.count("carry-source") > 0;
    net.given_source_rest = vm.count("given-rest") > 0;
  }
  if (vm.count("given-rest") && !vm.count("carry-source")) {
    throw po::error("--given-rest trains a carry-source model on the source's true rest: add --carry-source "
                    "(and --output skinned)");
  }
  return net;
}

network::TrainOptions train_options(const po::variables_map& vm, const network::DatasetExamples& examples) {
  network::TrainOptions train;
  train.epochs = vm["epochs"].as<int>();
  train.steps_per_epoch = vm["steps"].as<int>();
  train.batch = vm["batch"].as<int>();
  train.learning_rate = vm["lr"].as<double>();
  train.schedule = network::parse_schedule(vm["schedule"].as<std::string>());
  train.warmup_steps = vm["warmup"].as<int>();
  train.final_lr_fraction = vm["final-lr"].as<double>();
  train.clip_norm = vm["clip"].as<double>();
  train.weights = {vm["w-rec"].as<double>(), vm["w-int"].as<double>(), vm["w-ext"].as<double>(), vm["w-adv"].as<double>(),
                   vm["w-vel"].as<double>()};
  train.extrinsic_budget = vm["ext-budget"].as<int>();
  train.validation_examples = vm["validation"].as<int>();
  train.seed = vm["seed"].as<std::uint64_t>();
  train.device = vm["device"].as<std::string>();
  train.body = examples.reader().spec().body;
  train.decimate = examples.reader().spec().decimate;
  return train;
}

network::DistributedOptions distributed_options(const po::variables_map& vm) {
  network::DistributedOptions dist;
  dist.world_size = vm["world-size"].as<int>();
  dist.rank = vm["rank"].as<int>();
  dist.master_addr = vm["master-addr"].as<std::string>();
  dist.master_port = vm["master-port"].as<int>();
  if (vm.count("rendezvous")) dist.rendezvous = vm["rendezvous"].as<std::string>();
  dist.timeout_seconds = vm["timeout"].as<double>();
  if (dist.world_size <= 1 && dist.rank != 0) {
    throw po::error("--rank " + std::to_string(dist.rank) + " needs --world-size above it");
  }
  return dist;
}

network::TrainingSessionOptions session_options(const po::variables_map& vm) {
  network::TrainingSessionOptions o;
  o.checkpoint = vm["out"].as<std::string>();
  if (vm.count("log")) o.log = vm["log"].as<std::string>();
  if (vm.count("export")) o.export_model = vm["export"].as<std::string>();
  o.resume = vm.count("resume") > 0;
  return o;
}

// "rank R: S steps/s" and, data parallel, the allreduce figures and the parameter checksum.
std::string rank_figures(const network::TrainingSessionResult& result, int rank, const network::ProcessGroup* group,
                         const network::Trainer& trainer) {
  std::ostringstream figures;
  figures.precision(4);
  figures << "rank " << rank << ": "
          << (result.seconds > 0 ? static_cast<double>(result.steps_this_run) / result.seconds : 0.0) << " steps/s";
  if (group) {
    figures << ", allreduce "
            << (result.steps_this_run > 0 ? 1e3 * group->allreduce_seconds() / static_cast<double>(result.steps_this_run) : 0.0)
            << " ms/step in " << group->allreduce_calls() << " bucketed calls, parameter checksum "
            << trainer.parameter_checksum();
  }
  return figures.str();
}

// The architecture's own bounds and the schedule's, checked before the dataset is read: a bad value
// is a bad argument.
void check_architecture(const po::variables_map& vm) {
  try {
    // Any template, rig and shape basis size: the bounds do not depend on them.
    network::NetworkOptions net = network_options(vm, 1000, 31);
    if (net.carry_source) net.shape_components = 1;
    net.validate();
  } catch (const InvalidInput& e) {
    throw po::error(e.reason() + (e.hint().empty() ? "" : ". " + e.hint()));
  }
  try {
    network::parse_schedule(vm["schedule"].as<std::string>());
  } catch (const InvalidInput& e) {
    throw po::error("--schedule: " + e.reason() + ". " + e.hint());
  }
  if (vm["warmup"].as<int>() < 0) throw po::invalid_option_value("--warmup (0 or more steps)");
  const double final_lr = vm["final-lr"].as<double>(), clip = vm["clip"].as<double>();
  if (!(final_lr >= 0 && final_lr <= 1)) throw po::invalid_option_value("--final-lr (a fraction from 0 to 1)");
  if (!(clip >= 0) || !std::isfinite(clip)) throw po::invalid_option_value("--clip (a finite norm, 0 or more)");
  subjects_from(vm, "selection-subjects");
  if (vm["output"].as<std::string>() == "skinned" && !vm.count("rest-identity")) {
    throw po::error("--output skinned poses the identity's rest mesh: add --rest-identity");
  }
}

int run(const po::variables_map& vm, CommandContext& context) {
  check_architecture(vm);
  if (const int nproc = vm["nproc"].as<int>(); nproc > 0) return launch(nproc, vm, context);
  const int threads = vm["threads"].as<int>();
  if (threads < 0) throw po::invalid_option_value("--threads (0 or more)");
  network::configure_cpu_runtime(threads);

  network::DatasetExampleOptions data;
  data.window = vm["window"].as<int>();
  data.stride = vm["stride"].as<int>();
  data.rest_identity = vm.count("rest-identity") > 0;
  data.seed = vm["seed"].as<std::uint64_t>();
  data.selection_subjects = subjects_from(vm, "selection-subjects");
  auto examples = std::make_shared<network::DatasetExamples>(vm["data"].as<std::string>(), data);
  const network::TrainOptions train = train_options(vm, *examples);
  const network::TrainingSessionOptions options = session_options(vm);
  const network::DistributedOptions dist = distributed_options(vm);
  network::NetworkOptions net = network_options(vm, static_cast<int>(examples->num_vertices()), 0);
  network::SkinningRig rig;
  if (net.output == network::OutputKind::kSkinned) {
    rig = network::dataset_rig(examples->reader());
    net.num_joints = rig.num_joints();
    if (net.carry_source) net.shape_components = static_cast<int>(rig.shape_basis.cols());
  }
  network::Trainer trainer(net, train, examples);
  if (net.output == network::OutputKind::kSkinned) trainer.generator()->set_rig(rig);
  std::shared_ptr<network::ProcessGroup> group;
  if (dist.world_size > 1) {
    group = std::make_shared<network::GlooProcessGroup>(dist);
    log::info("rank ", dist.rank, " of ", dist.world_size, " joined; global batch ", dist.world_size * train.batch);
  }
  network::TrainingSession session(trainer, options, group);
  const std::size_t total = static_cast<std::size_t>(train.epochs) * static_cast<std::size_t>(train.steps_per_epoch);
  Progress progress(context.err, "train", Progress::stderr_is_terminal(), !session.leader() || log::level() > log::Level::kInfo);
  double running = 0;
  const network::TrainingSessionResult result = session.run([&](const network::StepLosses& l) {
    running = running == 0 ? l.generator_total : 0.98 * running + 0.02 * l.generator_total;
    std::ostringstream note;
    note.precision(4);
    note << "loss " << running;
    progress.update(static_cast<std::size_t>(trainer.steps_taken()), total, note.str());
  });
  progress.finish();
  if (group || log::level() <= log::Level::kInfo) context.out << rank_figures(result, dist.rank, group.get(), trainer) << "\n";
  if (!result.leader) return kSuccess;
  if (!options.export_model.empty()) context.out << "exported " << options.export_model.string() << "\n";
  context.out << "trained " << options.checkpoint.string() << ": " << result.epochs_done << " epochs, "
              << result.steps_taken << " steps; log " << result.log.string() << "\n";
  return kSuccess;
}

}  // namespace

Command train_command() {
  return {"train", "train the network on a dataset", describe, run,
          "--data DIR --out MODEL.pt [--epochs N --steps N --width W --temporal global|pointwise|none]"};
}

}  // namespace tstn::cli
