#include "tstn/evaluation/protocol/evaluation_protocol.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "tstn/evaluation/metrics/per_vertex_error.h"
#include "tstn/evaluation/metrics/sequence_metrics.h"
#include "tstn/evaluation/report/heat_map.h"
#include "tstn/evaluation/report/render.h"
#include "tstn/geometry/bodies/load_body_model.h"
#include "tstn/geometry/core/atomic_file.h"
#include "tstn/geometry/core/error.h"
#include "tstn/geometry/core/log.h"
#include "tstn/geometry/core/median.h"
#include "tstn/geometry/core/random.h"
#include "tstn/geometry/core/timing.h"
#include "tstn/geometry/mesh/centroid.h"

namespace tstn::eval {
namespace {

geometry::MeshSequence first_frames(geometry::MeshSequence s, int frames) {
  if (frames > 0 && s.num_frames() > frames) s.frames.resize(static_cast<std::size_t>(frames));
  return s;
}

std::string format_seconds(double s) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(1) << s << " s";
  return out.str();
}

bool same(const Triple& a, const Triple& b) {
  return a.source == b.source && a.target == b.target && a.motion == b.motion;
}

// The mean of one metric over a column's sequences; NaN without any.
template <typename Get>
double mean_of(const std::vector<SequenceMetrics>& metrics, Get get) {
  double sum = 0.0;
  for (const auto& m : metrics) sum += get(m);
  return metrics.empty() ? std::nan("") : sum / static_cast<double>(metrics.size());
}

}  // namespace

std::vector<TableRow> table_one_rows() {
  return {{"HDF", "cm", 2, true},           {"RMSD", "cm", 2, true},
          {"velocity L2", "mm/frame", 2, true}, {"velocity direction", "deg", 1, true},
          {"edge error", "%", 2, true},     {"contact F1", "", 3, false},
          {"penetrating vertices", "per frame", 1, true}, {"time", "ms/frame", 1, true}};
}

std::vector<Triple> pick_triples(const geometry::DatasetReader& reader, geometry::Split split, int count,
                                 std::uint64_t seed) {
  std::vector<Triple> all;
  for (int m : reader.motions(split)) {
    const auto& ids = reader.performers(m);
    for (int s : ids) {
      for (int t : ids) {
        if (s != t) all.push_back({s, t, m});
      }
    }
  }
  geometry::seeded_shuffle(all, seed);
  if (static_cast<int>(all.size()) > count) all.resize(static_cast<std::size_t>(count));
  return all;
}

EvaluationProtocol::EvaluationProtocol(const std::filesystem::path& dataset, EvaluationOptions options)
    : path_(dataset), options_(std::move(options)), reader_(dataset) {
  reader_.verify();
  if (options_.splits.empty()) throw InvalidInput("the evaluation needs a split", {}, "evaluate train, val or both");
  if (options_.pairs < 1) throw InvalidInput("the evaluation needs at least 1 triple per split");
  for (auto split : options_.splits) triples_.push_back(pick_triples(reader_, split, options_.pairs, options_.seed));
  if (!options_.contacts) return;
  const auto& spec = reader_.spec();
  try {
    const auto body = geometry::load_body_model(spec.body, spec.decimate);
    if (body->num_vertices() != reader_.num_vertices()) {
      throw ModelError("the body model's template differs from the dataset's");
    }
    part_labels_ = body->part_labels();
    part_parents_ = body->skeleton().parents;
    parts_.emplace(body->part_labels(), body->skeleton().parents, reader_.faces());
  } catch (const Error& e) {
    log::warn("no contact rows: the dataset's body \"", spec.body, "\" could not be loaded (", e.what(), ")");
  }
}

EvaluationResult EvaluationProtocol::run(const std::string& title, const std::vector<ProtocolMethod>& methods) const {
  std::vector<std::string> labels, split_names;
  for (const auto& m : methods) labels.push_back(m.label);
  for (auto s : options_.splits) split_names.push_back(s == geometry::Split::kTrain ? "Train" : "Val");
  EvaluationResult result{ResultsTable(title, labels, split_names, table_one_rows())};
  std::size_t total = 0, done = 0;
  for (const auto& t : triples_) total += t.size() * methods.size();
  for (std::size_t mi = 0; mi < methods.size(); ++mi) {
    const auto start = std::chrono::steady_clock::now();
    const ProtocolMethod& method = methods[mi];
    try {
      evaluate_column(method, mi, result.table, done, total);
      result.table.add_note(method.label + " (" + method.description + "): " +
                            format_seconds(geometry::seconds_since(start)) + " wall in all");
    } catch (const Error& e) {
      result.failed = true;
      log::error(method.label, ": ", e.what());
      result.table.add_note(method.label + " (" + method.description + ") failed: " + e.what());
    }
  }
  std::size_t pairs = 0;
  for (const auto& t : triples_) pairs = std::max(pairs, t.size());
  result.table.add_note("Means over " + std::to_string(pairs) + " (source, target, motion) triples per split of " +
                        path_.string() + ", each predicted frame translated onto the truth's centroid " +
                        "before measuring. HDF: symmetric vertex Hausdorff; RMSD: root-mean-square vertex error; edge " +
                        "error: mean |edge length / identity rest length - 1|; contact F1 over in-contact vertices (1 cm).");
  return result;
}

void EvaluationProtocol::evaluate_column(const ProtocolMethod& method, std::size_t column, ResultsTable& table,
                                         std::size_t& done, std::size_t total) const {
  if (method.prepare) method.prepare();
  const geometry::BodyParts* parts = parts_ ? &*parts_ : nullptr;
  for (std::size_t si = 0; si < options_.splits.size(); ++si) {
    std::vector<SequenceMetrics> metrics;
    std::vector<double> frame_seconds;
    for (const Triple& tr : triples_[si]) {
      if (options_.progress) options_.progress(done, total, method.label);
      ++done;
      const geometry::MeshSequence truth = first_frames(reader_.sequence(tr.target, tr.motion), options_.frames);
      const geometry::Mesh identity = reader_.rest_mesh(tr.target);
      TransferPrediction prediction;
      if (method.transfer) {
        const geometry::MeshSequence motion = first_frames(reader_.sequence(tr.source, tr.motion), options_.frames);
        const geometry::Mesh source_rest = reader_.rest_mesh(tr.source);
        prediction = method.transfer({identity, motion, source_rest});
      } else {
        prediction.sequence = truth;
      }
      frame_seconds.insert(frame_seconds.end(), prediction.frame_seconds.begin(), prediction.frame_seconds.end());
      metrics.push_back(sequence_metrics(truth, prediction.sequence, identity, parts));
      if (options_.splits[si] == geometry::Split::kValidation && draws_heat_map(tr)) {
        write_heat_map(tr, method.label, truth, prediction.sequence);
      }
    }
    table.set(kHdfRow, column, si, 100.0 * mean_of(metrics, [](const auto& m) { return m.hausdorff; }));
    table.set(kRmsdRow, column, si, 100.0 * mean_of(metrics, [](const auto& m) { return m.rmsd; }));
    table.set(kVelocityRow, column, si, 1000.0 * mean_of(metrics, [](const auto& m) { return m.velocity.l2; }));
    table.set(kDirectionRow, column, si, mean_of(metrics, [](const auto& m) { return m.velocity.direction_degrees; }));
    table.set(kEdgeRow, column, si, 100.0 * mean_of(metrics, [](const auto& m) { return m.edges.mean; }));
    if (parts) {
      table.set(kContactF1Row, column, si, mean_of(metrics, [](const auto& m) { return m.contacts->f1; }));
      table.set(kPenetrationRow, column, si,
                mean_of(metrics, [](const auto& m) { return m.contacts->penetrating_per_frame; }));
    }
    if (!frame_seconds.empty()) table.set(kTimeRow, column, si, 1000.0 * geometry::median(frame_seconds));
  }
}

bool EvaluationProtocol::draws_heat_map(const Triple& triple) const {
  if (options_.heat_maps.empty()) return false;
  const auto& val = triples_.back();
  const auto k = static_cast<std::size_t>(std::clamp(options_.heat_map_triples, 0, static_cast<int>(val.size())));
  return std::any_of(val.begin(), val.begin() + static_cast<std::ptrdiff_t>(k),
                     [&](const Triple& t) { return same(t, triple); });
}

// The middle frame's per-vertex error as a coloured PLY, and a PNG of truth and method side by side.
void EvaluationProtocol::write_heat_map(const Triple& tr, const std::string& label, const geometry::MeshSequence& truth,
                                        const geometry::MeshSequence& prediction) const {
  namespace fs = std::filesystem;
  const fs::path& folder = options_.heat_maps;
  geometry::create_folder(folder);
  const std::size_t t = truth.frames.size() / 2;
  const geometry::MeshSequence aligned = geometry::align_centroids(truth, prediction);
  const Eigen::VectorXd error = per_vertex_error(truth.frames[t], aligned.frames[t]);
  const auto& spec = reader_.spec();
  const std::string stem = spec.identities[static_cast<std::size_t>(tr.source)].name + "-to-" +
                           spec.identities[static_cast<std::size_t>(tr.target)].name + "_" +
                           spec.motions[static_cast<std::size_t>(tr.motion)].name + "_f" + std::to_string(t);
  std::string safe_label = label;
  std::replace_if(safe_label.begin(), safe_label.end(), [](char c) { return !std::isalnum(static_cast<unsigned char>(c)); }, '_');
  const HeatScale scale{options_.heat_max};
  const geometry::Mesh mesh{aligned.frames[t], reader_.faces()};
  write_heat_map_ply(folder / (stem + "_" + safe_label + ".ply"), mesh, error, scale);
  RenderItem truth_item{{truth.frames[t], reader_.faces()}, {}};
  RenderItem item{mesh, heat_colours(error, scale)};
  RenderOptions render_options;
  render_options.width = 800;
  render_options.height = 600;
  write_png(folder / (stem + "_" + safe_label + ".png"), render({truth_item, item}, render_options));
}

}  // namespace tstn::eval
