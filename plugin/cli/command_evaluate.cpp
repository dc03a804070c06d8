// tstn evaluate: the paper's Table 1 (and, from a list of trained configurations, Tables 2 and 3)
// for any set of methods on a dataset's training and validation splits.
#include <filesystem>
#include <optional>

#include "cli.h"
#include "command.h"
#include "progress.h"
#include "tstn/evaluation/protocol/evaluation_protocol.h"
#include "tstn/geometry/core/atomic_file.h"
#include "tstn/geometry/core/error.h"
#include "tstn/geometry/core/log.h"
#include "tstn/methods/evaluate_methods.h"
#include "tstn/network/model/runtime.h"

namespace tstn::cli {
namespace {

void describe(po::options_description& options, po::positional_options_description& positional) {
  options.add_options()
      ("data", po::value<std::string>()->required(), "dataset folder (tstn generate)")
      ("methods", po::value<std::vector<std::string>>()->multitoken(),
       "methods as [LABEL=]NAME[:MODEL], e.g. tstn:model.pt npt:single.pt dt cpst (default: tstn dt cpst); pose-copy and identity-copy are added to every table; "
       "truth adds the ground truth measured against itself, the reference for edge error and penetrations")
      ("ablation", po::value<std::vector<std::string>>()->multitoken(),
       "trained configurations as LABEL=tstn:MODEL...: a second table with one column each (Tables 2 and 3)")
      ("pairs", po::value<int>()->default_value(6), "(source, target, motion) triples evaluated per split")
      ("frames", po::value<int>()->default_value(0), "frames of each motion used (0: all)")
      ("splits", po::value<std::string>()->default_value("train,val"), "train, val or train,val")
      ("seed", po::value<std::uint64_t>()->default_value(1), "picks the triples")
      ("out,o", po::value<std::string>(), "folder for table.md, table.csv, table.json and heat maps")
      ("heat-maps", po::value<int>()->default_value(1), "validation triples exported as heat maps (with --out)")
      ("heat-max", po::value<double>()->default_value(0.05, "0.05"), "error drawn red in heat maps, metres (0: each map's max)")
      ("no-contacts", "skip the contact and penetration rows (they need the dataset's body model)")
      ("threads", po::value<int>()->default_value(0), "intra-op threads (0: all cores)")
      ("device", po::value<std::string>()->default_value("cpu"), "networks: cpu, cuda, cuda:N or auto")
      ("stride", po::value<int>()->default_value(0), "networks: frames between windows (0: half a window)")
      ("smooth", po::value<double>()->default_value(0.0, "0"),
       "networks: the correction to the pose low-passed over time, Gaussian sigma in frames (0: off)")
      ("per-frame-rest", "carry-source networks trained on the estimate: estimate the source's rest from each frame "
       "alone, as in training (default: once for the motion; a model trained with --given-rest takes the dataset's "
       "source rest, which dt and cpst are given too)")
      ("estimate-rest", "carry-source networks: estimate the source's rest once, from frames spread over the whole "
       "motion, instead of taking the dataset's (what a motion without its rest gets)")
      ("title", po::value<std::string>()->default_value("Table 1: shape and motion transfer"), "the table's title")
      ("json", "print the table as JSON instead of Markdown");
  positional.add("methods", -1);
}

MethodSpec parse_method(const std::string& text) {
  try {
    return parse_method_spec(text);
  } catch (const InvalidInput& e) {
    throw po::error(e.reason());
  }
}

std::vector<geometry::Split> parse_splits(const std::string& splits) {
  std::vector<geometry::Split> out;
  if (splits.find("train") != std::string::npos) out.push_back(geometry::Split::kTrain);
  if (splits.find("val") != std::string::npos) out.push_back(geometry::Split::kValidation);
  if (out.empty()) throw po::error("--splits takes train, val or train,val, got \"" + splits + "\"");
  return out;
}

void write_tables(const std::filesystem::path& folder, const std::string& stem, const eval::ResultsTable& table) {
  geometry::create_folder(folder);
  auto write = [&](const std::string& ext, const std::string& text) {
    geometry::write_file_atomically(folder / (stem + ext), [&](std::ostream& s) { s << text; });
  };
  write(".md", table.markdown());
  write(".csv", table.csv());
  write(".json", table.json());
}

int run(const po::variables_map& vm, CommandContext& context) {
  network::configure_cpu_runtime(vm["threads"].as<int>());
  std::vector<MethodSpec> methods, ablation;
  if (vm.count("methods")) {
    for (const auto& m : vm["methods"].as<std::vector<std::string>>()) methods.push_back(parse_method(m));
  } else {
    methods = default_method_specs();
  }
  if (vm.count("ablation")) {
    for (const auto& m : vm["ablation"].as<std::vector<std::string>>()) ablation.push_back(parse_method(m));
  }
  MethodOptions method_options;
  method_options.device = vm["device"].as<std::string>();
  method_options.stride = vm["stride"].as<int>();
  method_options.smoothing = vm["smooth"].as<double>();
  method_options.per_frame_rest = vm.count("per-frame-rest") > 0;
  method_options.estimate_source_rest = vm.count("estimate-rest") > 0;
  if (method_options.per_frame_rest && method_options.estimate_source_rest) {
    throw po::error("--per-frame-rest and --estimate-rest are two ways to estimate the rest: give one");
  }
  eval::EvaluationOptions options;
  options.splits = parse_splits(vm["splits"].as<std::string>());
  options.pairs = vm["pairs"].as<int>();
  if (options.pairs < 1) throw po::error("--pairs must be at least 1");
  options.frames = vm["frames"].as<int>();
  options.seed = vm["seed"].as<std::uint64_t>();
  options.contacts = !vm.count("no-contacts");
  if (vm.count("out")) options.heat_maps = std::filesystem::path(vm["out"].as<std::string>()) / "heat_maps";
  options.heat_map_triples = vm["heat-maps"].as<int>();
  options.heat_max = vm["heat-max"].as<double>();
  std::optional<Progress> progress;  // one bar per table
  options.progress = [&progress](std::size_t done, std::size_t total, const std::string& label) {
    progress->update(done, total, label);
  };
  auto evaluate_table = [&](const eval::EvaluationProtocol& protocol, const std::string& title,
                            const std::vector<MethodSpec>& specs) {
    progress.emplace(context.err, "evaluate", Progress::stderr_is_terminal(), log::level() > log::Level::kInfo);
    eval::EvaluationResult result = evaluate_methods(protocol, title, specs, method_options);
    progress->finish();
    return result;
  };

  const eval::EvaluationProtocol protocol(vm["data"].as<std::string>(), options);
  // Issue 31: a split without a triple filled its column with n/a and said nothing.
  for (std::size_t k = 0; k < options.splits.size(); ++k) {
    if (!protocol.triples(k).empty()) continue;
    int identities = 0;
    for (const auto& i : protocol.dataset().spec().identities) identities += i.split == options.splits[k];
    const std::string split = geometry::split_name(options.splits[k]);
    context.err << "evaluate: the " << split << " split has no (source, target, motion) triple: a triple needs two "
                << "identities that perform one motion, and it has " << identities << " identit"
                << (identities == 1 ? "y" : "ies") << "; its columns say n/a. Generate the dataset with "
                << "--identities TRAIN+VAL, each at least 2, or leave it out with --splits.\n";
  }
  const eval::EvaluationResult table = evaluate_table(protocol, vm["title"].as<std::string>(), methods);
  std::optional<eval::EvaluationResult> ablation_table;
  if (!ablation.empty()) ablation_table = evaluate_table(protocol, "Ablation", ablation);
  if (vm.count("out")) {
    write_tables(vm["out"].as<std::string>(), "table", table.table);
    if (ablation_table) write_tables(vm["out"].as<std::string>(), "ablation", ablation_table->table);
  }
  const bool json = vm.count("json") > 0;
  context.out << (json ? table.table.json() : table.table.markdown());
  if (ablation_table) context.out << "\n" << (json ? ablation_table->table.json() : ablation_table->table.markdown());
  return table.failed || (ablation_table && ablation_table->failed) ? kFailure : kSuccess;
}

}  // namespace

Command evaluate_command() {
  return {"evaluate", "the paper's tables for methods on a dataset", describe, run,
          "--data DIR [METHOD...] [--pairs N --out DIR --ablation LABEL=tstn:MODEL...]"};
}

}  // namespace tstn::cli
