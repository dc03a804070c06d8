// tstn evaluate: the paper's Table 1 (and, from a list of trained configurations, Tables 2 and 3)
// for any set of methods on a dataset's training and validation splits.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "cli.h"
#include "command.h"
#include "progress.h"
#include "tstn/error.h"
#include "tstn/eval/heat_map.h"
#include "tstn/eval/per_vertex_error.h"
#include "tstn/eval/render.h"
#include "tstn/eval/sequence_metrics.h"
#include "tstn/eval/table.h"
#include "tstn/geometry/atomic_file.h"
#include "tstn/geometry/dataset_reader.h"
#include "tstn/geometry/internal/splitmix.h"
#include "tstn/geometry/load_body_model.h"
#include "tstn/log.h"
#include "tstn/methods.h"
#include "tstn/network/runtime.h"

namespace tstn::cli {
namespace {

void describe(po::options_description& options, po::positional_options_description& positional) {
  options.add_options()
      ("data", po::value<std::string>()->required(), "dataset folder (tstn generate)")
      ("methods", po::value<std::vector<std::string>>()->multitoken(),
       "methods as [LABEL=]NAME[:MODEL], e.g. tstn:model.pt npt:single.pt dt cpst (default: tstn dt cpst); "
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
      ("title", po::value<std::string>()->default_value("Table 1: shape and motion transfer"), "the table's title")
      ("json", "print the table as JSON instead of Markdown");
  positional.add("methods", -1);
}

struct Triple {
  int source, target, motion;
};

struct MethodSpec {
  std::string label, spec;
};

// [LABEL=]NAME[:MODEL]. The label may itself hold '=' ("T=4=tstn:t4.pt"): the spec starts after
// the first '=' that a registered method name follows.
MethodSpec parse_method(const std::string& text) {
  auto names = method_names();
  names.push_back("truth");
  for (auto eq = text.find('='); eq != std::string::npos; eq = text.find('=', eq + 1)) {
    const std::string rest = text.substr(eq + 1);
    if (eq > 0 && std::find(names.begin(), names.end(), rest.substr(0, rest.find(':'))) != names.end()) {
      return {text.substr(0, eq), rest};
    }
  }
  if (text.find('=') != std::string::npos) {
    throw po::error("method \"" + text + "\" should read LABEL=NAME[:MODEL] with NAME one of tstn, npt, dt, cpst");
  }
  return {text.substr(0, text.find(':')), text};
}

std::vector<Triple> pick_triples(const geometry::DatasetReader& reader, geometry::Split split, int count,
                                 std::uint64_t seed) {
  std::vector<Triple> all;
  const auto ids = reader.identities(split);
  for (int m : reader.motions(split)) {
    for (int s : ids) {
      for (int t : ids) {
        if (s != t) all.push_back({s, t, m});
      }
    }
  }
  for (std::size_t i = all.size(); i > 1; --i) {
    std::swap(all[i - 1], all[geometry::internal::splitmix64(seed * 0x9e37 + i) % i]);
  }
  if (static_cast<int>(all.size()) > count) all.resize(static_cast<std::size_t>(count));
  return all;
}

geometry::MeshSequence first_frames(geometry::MeshSequence s, int frames) {
  if (frames > 0 && s.num_frames() > frames) s.frames.resize(static_cast<std::size_t>(frames));
  return s;
}

enum Row { kHdf, kRmsd, kVelocity, kDirection, kEdge, kContactF1, kPenetration, kTime, kNumRows };

std::vector<eval::TableRow> table_rows() {
  return {{"HDF", "cm", 2, true},           {"RMSD", "cm", 2, true},
          {"velocity L2", "mm/frame", 2, true}, {"velocity direction", "deg", 1, true},
          {"edge error", "%", 2, true},     {"contact F1", "", 3, false},
          {"penetrating vertices", "per frame", 1, true}, {"time", "ms/frame", 1, true}};
}

class Evaluator {
 public:
  Evaluator(const po::variables_map& vm, CommandContext& context)
      : vm_(vm), context_(context), reader_(vm["data"].as<std::string>()) {
    const std::string splits = vm["splits"].as<std::string>();
    if (splits.find("train") != std::string::npos) splits_.push_back(geometry::Split::kTrain);
    if (splits.find("val") != std::string::npos) splits_.push_back(geometry::Split::kValidation);
    if (splits_.empty()) throw po::error("--splits takes train, val or train,val, got \"" + splits + "\"");
    const int pairs = vm["pairs"].as<int>();
    if (pairs < 1) throw po::error("--pairs must be at least 1");
    for (auto split : splits_) triples_.push_back(pick_triples(reader_, split, pairs, vm["seed"].as<std::uint64_t>()));
    options_.device = vm["device"].as<std::string>();
    if (!vm.count("no-contacts")) load_parts();
  }

  eval::ResultsTable run(const std::string& title, const std::vector<MethodSpec>& methods, bool& failed) {
    std::vector<std::string> labels, split_names;
    for (const auto& m : methods) labels.push_back(m.label);
    for (auto s : splits_) split_names.push_back(s == geometry::Split::kTrain ? "Train" : "Val");
    eval::ResultsTable table(title, labels, split_names, table_rows());
    std::size_t total = 0, done = 0;
    for (const auto& t : triples_) total += t.size() * methods.size();
    Progress progress(context_.err, "evaluate", Progress::stderr_is_terminal(), log::level() > log::Level::kInfo);
    for (std::size_t mi = 0; mi < methods.size(); ++mi) {
      const auto start = std::chrono::steady_clock::now();
      try {
        // "truth" is the ground truth measured against itself: the reference for rows the truth does
        // not score perfectly (its own edge stretch from skinning and dynamics, its own penetrations).
        const bool truth = methods[mi].spec == "truth";
        const DeformationTransfer::Ptr method = truth ? nullptr : create_method_from_spec(methods[mi].spec, options_);
        if (method) method->prepare();
        for (std::size_t si = 0; si < splits_.size(); ++si) {
          std::vector<eval::SequenceMetrics> metrics;
          std::vector<double> frame_seconds;
          for (const Triple& tr : triples_[si]) {
            progress.update(done++, total, methods[mi].label);
            metrics.push_back(evaluate(method.get(), tr, frame_seconds, methods[mi].label, splits_[si]));
          }
          fill(table, mi, si, metrics, frame_seconds);
        }
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        table.add_note(methods[mi].label + " (" + methods[mi].spec + "): " + format_seconds(wall) + " wall in all");
      } catch (const Error& e) {
        failed = true;
        log::error(methods[mi].label, ": ", e.what());
        table.add_note(methods[mi].label + " (" + methods[mi].spec + ") failed: " + e.what());
      }
    }
    progress.finish();
    std::size_t pairs = 0;
    for (const auto& t : triples_) pairs = std::max(pairs, t.size());
    table.add_note("Means over " + std::to_string(pairs) + " (source, target, motion) triples per split of " +
                   vm_["data"].as<std::string>() + ", each predicted frame translated onto the truth's centroid " +
                   "before measuring. HDF: symmetric vertex Hausdorff; RMSD: root-mean-square vertex error; edge " +
                   "error: mean |edge length / identity rest length - 1|; contact F1 over in-contact vertices (1 cm).");
    return table;
  }

 private:
  void load_parts() {
    const auto& spec = reader_.spec();
    try {
      const auto body = geometry::load_body_model(spec.body, spec.decimate);
      if (body->num_vertices() != reader_.num_vertices()) throw ModelError("the body model's template differs from the dataset's");
      options_.part_labels = body->part_labels();
      options_.part_parents = body->skeleton().parents;
      parts_.emplace(body->part_labels(), body->skeleton().parents, reader_.faces());
    } catch (const Error& e) {
      log::warn("no contact rows: the dataset's body \"", spec.body, "\" could not be loaded (", e.what(), ")");
    }
  }

  // method null: the truth itself.
  eval::SequenceMetrics evaluate(DeformationTransfer* method, const Triple& tr, std::vector<double>& frame_seconds,
                                 const std::string& label, geometry::Split split) {
    const int frames = vm_["frames"].as<int>();
    const geometry::MeshSequence truth = first_frames(reader_.sequence(tr.target, tr.motion), frames);
    const geometry::Mesh identity = reader_.rest_mesh(tr.target);
    TransferResult result;
    if (method) {
      const geometry::MeshSequence motion = first_frames(reader_.sequence(tr.source, tr.motion), frames);
      if (method->needs_source_rest()) method->set_source_rest(reader_.rest_mesh(tr.source));
      result = method->transfer(identity, motion);
    } else {
      result.sequence = truth;
    }
    frame_seconds.insert(frame_seconds.end(), result.timings.frame_seconds.begin(), result.timings.frame_seconds.end());
    const eval::SequenceMetrics m =
        eval::sequence_metrics(truth, result.sequence, identity, parts_ ? &*parts_ : nullptr);
    if (split == geometry::Split::kValidation && heat_maps_left(tr)) write_heat_map(tr, label, truth, result.sequence);
    return m;
  }

  bool heat_maps_left(const Triple& tr) const {
    if (!vm_.count("out")) return false;
    const auto& val = triples_.back();
    const int k = std::min<int>(vm_["heat-maps"].as<int>(), static_cast<int>(val.size()));
    for (int i = 0; i < k; ++i) {
      if (val[static_cast<std::size_t>(i)].source == tr.source && val[static_cast<std::size_t>(i)].target == tr.target &&
          val[static_cast<std::size_t>(i)].motion == tr.motion) {
        return true;
      }
    }
    return false;
  }

  // The middle frame's per-vertex error as a coloured PLY, and a PNG of truth and method side by side.
  void write_heat_map(const Triple& tr, const std::string& label, const geometry::MeshSequence& truth,
                      const geometry::MeshSequence& prediction) {
    namespace fs = std::filesystem;
    const fs::path folder = fs::path(vm_["out"].as<std::string>()) / "heat_maps";
    fs::create_directories(folder);
    const std::size_t t = truth.frames.size() / 2;
    const geometry::MeshSequence aligned = eval::align_centroids(truth, prediction);
    const Eigen::VectorXd error = eval::per_vertex_error(truth.frames[t], aligned.frames[t]);
    const std::string stem = reader_.spec().identities[static_cast<std::size_t>(tr.source)].name + "-to-" +
                             reader_.spec().identities[static_cast<std::size_t>(tr.target)].name + "_" +
                             reader_.spec().motions[static_cast<std::size_t>(tr.motion)].name + "_f" + std::to_string(t);
    std::string safe_label = label;
    std::replace_if(safe_label.begin(), safe_label.end(), [](char c) { return !std::isalnum(static_cast<unsigned char>(c)); }, '_');
    const eval::HeatScale scale{vm_["heat-max"].as<double>()};
    const geometry::Mesh mesh{aligned.frames[t], reader_.faces()};
    eval::write_heat_map_ply(folder / (stem + "_" + safe_label + ".ply"), mesh, error, scale);
    eval::RenderItem truth_item{{truth.frames[t], reader_.faces()}, {}};
    eval::RenderItem item{mesh, eval::heat_colours(error, scale)};
    eval::RenderOptions render;
    render.width = 800;
    render.height = 600;
    eval::write_png(folder / (stem + "_" + safe_label + ".png"), eval::render({truth_item, item}, render));
  }

  void fill(eval::ResultsTable& table, std::size_t mi, std::size_t si, const std::vector<eval::SequenceMetrics>& metrics,
            std::vector<double>& frame_seconds) const {
    auto mean = [&](auto get) {
      double sum = 0.0;
      for (const auto& m : metrics) sum += get(m);
      return metrics.empty() ? std::nan("") : sum / static_cast<double>(metrics.size());
    };
    table.set(kHdf, mi, si, 100.0 * mean([](const auto& m) { return m.hausdorff; }));
    table.set(kRmsd, mi, si, 100.0 * mean([](const auto& m) { return m.rmsd; }));
    table.set(kVelocity, mi, si, 1000.0 * mean([](const auto& m) { return m.velocity.l2; }));
    table.set(kDirection, mi, si, mean([](const auto& m) { return m.velocity.direction_degrees; }));
    table.set(kEdge, mi, si, 100.0 * mean([](const auto& m) { return m.edges.mean; }));
    if (parts_) {
      table.set(kContactF1, mi, si, mean([](const auto& m) { return m.contacts->f1; }));
      table.set(kPenetration, mi, si, mean([](const auto& m) { return m.contacts->penetrating_per_frame; }));
    }
    if (!frame_seconds.empty()) {
      std::nth_element(frame_seconds.begin(), frame_seconds.begin() + frame_seconds.size() / 2, frame_seconds.end());
      table.set(kTime, mi, si, 1000.0 * frame_seconds[frame_seconds.size() / 2]);  // median
    }
  }

  static std::string format_seconds(double s) {
    std::ostringstream out;
    out << std::fixed << std::setprecision(1) << s << " s";
    return out.str();
  }

  const po::variables_map& vm_;
  CommandContext& context_;
  geometry::DatasetReader reader_;
  std::vector<geometry::Split> splits_;
  std::vector<std::vector<Triple>> triples_;
  MethodOptions options_;
  std::optional<geometry::BodyParts> parts_;
};

void write_tables(const std::filesystem::path& folder, const std::string& stem, const eval::ResultsTable& table) {
  std::filesystem::create_directories(folder);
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
  for (const auto& m : vm.count("methods") ? vm["methods"].as<std::vector<std::string>>()
                                           : std::vector<std::string>{"tstn", "dt", "cpst"}) {
    methods.push_back(parse_method(m));
  }
  if (vm.count("ablation")) {
    for (const auto& m : vm["ablation"].as<std::vector<std::string>>()) ablation.push_back(parse_method(m));
  }
  Evaluator evaluator(vm, context);
  bool failed = false;
  const eval::ResultsTable table = evaluator.run(vm["title"].as<std::string>(), methods, failed);
  std::optional<eval::ResultsTable> ablation_table;
  if (!ablation.empty()) ablation_table = evaluator.run("Ablation", ablation, failed);
  if (vm.count("out")) {
    write_tables(vm["out"].as<std::string>(), "table", table);
    if (ablation_table) write_tables(vm["out"].as<std::string>(), "ablation", *ablation_table);
  }
  context.out << (vm.count("json") ? table.json() : table.markdown());
  if (ablation_table) context.out << "\n" << (vm.count("json") ? ablation_table->json() : ablation_table->markdown());
  return failed ? kFailure : kSuccess;
}

}  // namespace

Command evaluate_command() {
  return {"evaluate", "the paper's tables for methods on a dataset", describe, run,
          "--data DIR [METHOD...] [--pairs N --out DIR --ablation LABEL=tstn:MODEL...]"};
}

}  // namespace tstn::cli
