// The evaluation protocol of the paper's Table 1 (docs/design.md, Evaluation): for each split, a
// seeded sample of (source, target, motion) triples of a dataset; every method gives the target
// identity the source's motion; each prediction is scored against the target's own sequence of that
// motion, and the means per method and split fill the table. Tables 2 and 3 are the same protocol
// over a list of trained configurations. Methods come in as callables, so this module does not
// depend on the method registry (tstn/methods/evaluate_methods.h binds registered methods to it).
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "tstn/evaluation/report/table.h"
#include "tstn/geometry/bodies/contacts.h"
#include "tstn/geometry/core/split.h"
#include "tstn/geometry/dataset/dataset_reader.h"
#include "tstn/geometry/mesh/mesh.h"
#include "tstn/geometry/mesh/mesh_sequence.h"

namespace tstn::eval {

// One evaluated case, as a method sees it.
struct TransferCase {
  const geometry::Mesh& identity;         // the target identity at rest
  const geometry::MeshSequence& motion;   // the source identity performing the motion
  const geometry::Mesh& source_rest;      // the source identity at rest
};

struct TransferPrediction {
  geometry::MeshSequence sequence;        // the target performing the motion
  std::vector<double> frame_seconds;      // per frame, for the time row
};

// One column of the table.
struct ProtocolMethod {
  std::string label;                      // the column's header
  std::string description;                // how it was made, for the notes ("tstn:model.pt")
  // Called once before the first case; may throw tstn::Error, which fails this column alone.
  std::function<void()> prepare;
  // Null: the ground truth measured against itself, the reference for the rows that the truth
  // does not score perfectly (its own edge stretch and penetrations).
  std::function<TransferPrediction(const TransferCase&)> transfer;
};

struct Triple {
  int source = 0, target = 0, motion = 0;  // dataset identity, identity and motion indices
};

struct EvaluationOptions {
  int pairs = 6;                           // triples per split
  int frames = 0;                          // frames of each motion used (0: all)
  std::vector<geometry::Split> splits{geometry::Split::kTrain, geometry::Split::kValidation};
  std::uint64_t seed = 1;                  // picks the triples
  bool contacts = true;                    // contact and penetration rows (need the dataset's body)
  std::filesystem::path heat_maps;         // folder for heat-map PLY and PNG files; empty: none
  int heat_map_triples = 1;                // validation triples drawn as heat maps
  double heat_max = 0.05;                  // error drawn red, metres (0: each map's own maximum)
  // Called before each case: cases done, cases in all, and the current column's label.
  std::function<void(std::size_t, std::size_t, const std::string&)> progress;
};

struct EvaluationResult {
  ResultsTable table;
  bool failed = false;                     // some column failed (its note says why)
};

// The rows of Table 1, in order.
enum TableRowIndex { kHdfRow, kRmsdRow, kVelocityRow, kDirectionRow, kEdgeRow, kContactF1Row, kPenetrationRow,
                     kTimeRow };
std::vector<TableRow> table_one_rows();

// Every ordered pair of different performers of every motion of `split`, shuffled by
// `seed`, the first `count` kept.
std::vector<Triple> pick_triples(const geometry::DatasetReader& reader, geometry::Split split, int count,
                                 std::uint64_t seed);

class EvaluationProtocol {
 public:
  // Opens the dataset, verifies its checksums, and picks the triples. Throws tstn::InvalidInput for pairs < 1 or no split,
  // and what DatasetReader throws. Without the dataset's body model the contact rows stay empty,
  // with a warning in the log.
  EvaluationProtocol(const std::filesystem::path& dataset, EvaluationOptions options);

  // One table: a column per method, a Train and a Val value per row.
  EvaluationResult run(const std::string& title, const std::vector<ProtocolMethod>& methods) const;

  const geometry::DatasetReader& dataset() const { return reader_; }
  const std::vector<Triple>& triples(std::size_t split_index) const { return triples_.at(split_index); }
  // The template's body parts, when the dataset's body model loaded (what cpst and contacts need).
  const std::optional<geometry::BodyParts>& parts() const { return parts_; }
  const std::vector<int>& part_labels() const { return part_labels_; }
  const std::vector<int>& part_parents() const { return part_parents_; }

 private:
  void evaluate_column(const ProtocolMethod& method, std::size_t column, ResultsTable& table, std::size_t& done,
                       std::size_t total) const;
  void write_heat_map(const Triple& triple, const std::string& label, const geometry::MeshSequence& truth,
                      const geometry::MeshSequence& prediction) const;
  bool draws_heat_map(const Triple& triple) const;

  std::filesystem::path path_;
  EvaluationOptions options_;
  geometry::DatasetReader reader_;
  std::vector<std::vector<Triple>> triples_;
  std::optional<geometry::BodyParts> parts_;
  std::vector<int> part_labels_, part_parents_;
};

}  // namespace tstn::eval
