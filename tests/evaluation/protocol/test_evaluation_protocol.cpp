#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <set>
#include <tuple>

#include "test_support.h"
#include "tstn/evaluation/metrics/sequence_metrics.h"
#include "tstn/evaluation/protocol/evaluation_protocol.h"
#include "tstn/geometry/core/error.h"
#include "tstn/geometry/dataset/dataset.h"

namespace tstn::eval {
namespace {

using test::expect_error;
using test::TempDir;

// A small dataset, generated once: 3 training and 2 validation identities of the procedural body.
const std::filesystem::path& dataset() {
  static TempDir dir;
  static const std::filesystem::path path = [] {
    geometry::DatasetPlanOptions o;
    o.body = "procedural:600";
    o.train_identities = 3;
    o.validation_identities = 2;
    o.motions = {"walk"};
    o.frames_per_motion = 6;
    geometry::generate_dataset(geometry::plan_dataset(o), dir / "ds");
    return dir / "ds";
  }();
  return path;
}

// The source's frames unchanged: a method that has learnt nothing.
ProtocolMethod motion_copy() {
  return {"copy", "the motion unchanged", {}, [](const TransferCase& c) { return TransferPrediction{c.motion, {}}; }};
}

TEST(PickTriples, OrderedPairsOfDifferentIdentitiesOfTheSplitSeeded) {
  const geometry::DatasetReader reader(dataset());
  const auto ids = reader.identities(geometry::Split::kTrain);
  const auto all = pick_triples(reader, geometry::Split::kTrain, 1000, 7);
  ASSERT_EQ(all.size(), ids.size() * (ids.size() - 1) * reader.motions(geometry::Split::kTrain).size());
  std::set<std::tuple<int, int, int>> seen;
  for (const Triple& t : all) {
    EXPECT_NE(t.source, t.target);
    EXPECT_NE(std::find(ids.begin(), ids.end(), t.source), ids.end());
    EXPECT_NE(std::find(ids.begin(), ids.end(), t.target), ids.end());
    seen.insert({t.source, t.target, t.motion});
  }
  EXPECT_EQ(seen.size(), all.size());
  const auto again = pick_triples(reader, geometry::Split::kTrain, 3, 7);
  ASSERT_EQ(again.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(again[i].source, all[i].source);
  const auto val = pick_triples(reader, geometry::Split::kValidation, 10, 7);
  EXPECT_EQ(val.size(), 2u);  // two validation identities, one validation motion: two ordered pairs
}

// The table's figures for one triple, computed here by brute force from their definitions in
// DESIGN.md, without the library's metrics or its centroid alignment.
struct HandMetrics {
  double hdf = 0, rmsd = 0, velocity = 0, edge = 0;
};

HandMetrics hand_metrics(const geometry::MeshSequence& truth, const geometry::MeshSequence& prediction,
                         const geometry::Mesh& rest) {
  const auto frames = truth.frames.size();
  std::vector<Eigen::MatrixXd> moved(frames);
  for (std::size_t t = 0; t < frames; ++t) {  // each predicted frame onto the truth's centroid
    const Eigen::RowVector3d shift = truth.frames[t].colwise().mean() - prediction.frames[t].colwise().mean();
    moved[t] = prediction.frames[t].rowwise() + shift;
  }
  std::set<std::pair<int, int>> edges;
  for (Eigen::Index f = 0; f < rest.F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int a = rest.F(f, k), b = rest.F(f, (k + 1) % 3);
      edges.insert({std::min(a, b), std::max(a, b)});
    }
  }
  HandMetrics h;
  double velocity_terms = 0;
  for (std::size_t t = 0; t < frames; ++t) {
    const Eigen::MatrixXd& a = truth.frames[t];
    const Eigen::MatrixXd& b = moved[t];
    h.rmsd += std::sqrt((a - b).rowwise().squaredNorm().mean());
    double ab = 0, ba = 0;
    for (Eigen::Index i = 0; i < a.rows(); ++i) {
      ab = std::max(ab, std::sqrt((b.rowwise() - a.row(i)).rowwise().squaredNorm().minCoeff()));
      ba = std::max(ba, std::sqrt((a.rowwise() - b.row(i)).rowwise().squaredNorm().minCoeff()));
    }
    h.hdf += std::max(ab, ba);
    for (const auto& [i, j] : edges) {
      h.edge += std::abs((b.row(i) - b.row(j)).norm() / (rest.V.row(i) - rest.V.row(j)).norm() - 1.0);
    }
    if (t == 0) continue;
    const Eigen::MatrixXd d = (b - moved[t - 1]) - (a - truth.frames[t - 1]);
    h.velocity += d.rowwise().norm().sum();
    velocity_terms += static_cast<double>(d.rows());
  }
  h.hdf /= static_cast<double>(frames);
  h.rmsd /= static_cast<double>(frames);
  h.velocity /= velocity_terms;
  h.edge /= static_cast<double>(frames * edges.size());
  return h;
}

TEST(EvaluationProtocol, TheTruthScoresZeroAndTheTableIsTheMeanOfHandComputedCases) {
  EvaluationOptions o;
  o.pairs = 3;
  const EvaluationProtocol protocol(dataset(), o);
  ProtocolMethod truth{"truth", "truth", {}, {}};
  // The copy moved by a different translation in every frame: the table measures it after moving each
  // frame back onto the truth's centroid, so that only the hand computation's alignment can cancel it.
  ProtocolMethod drifting{"drift", "the motion, drifting", {}, [](const TransferCase& c) {
                            geometry::MeshSequence s = c.motion;
                            for (std::size_t t = 0; t < s.frames.size(); ++t) {
                              s.frames[t].rowwise() += Eigen::RowVector3d(0.3 * t, -0.1 * t * t, 1.0);
                            }
                            return TransferPrediction{s, {}};
                          }};
  const EvaluationResult r = protocol.run("T", {truth, motion_copy(), drifting});
  EXPECT_FALSE(r.failed);
  for (std::size_t split = 0; split < 2; ++split) {
    EXPECT_EQ(r.table.get(kRmsdRow, 0, split), 0.0);
    EXPECT_EQ(r.table.get(kHdfRow, 0, split), 0.0);
    EXPECT_EQ(r.table.get(kVelocityRow, 0, split), 0.0);
    EXPECT_GT(r.table.get(kEdgeRow, 0, split), 0.0);  // the truth's own stretch against the rest pose
    EXPECT_TRUE(std::isnan(r.table.get(kTimeRow, 0, split)));  // the truth takes no time
    HandMetrics mean;
    const auto& triples = protocol.triples(split);
    ASSERT_FALSE(triples.empty());
    for (const Triple& t : triples) {
      const auto& d = protocol.dataset();
      const HandMetrics h = hand_metrics(d.sequence(t.target, t.motion), d.sequence(t.source, t.motion), d.rest_mesh(t.target));
      mean.hdf += h.hdf / static_cast<double>(triples.size());
      mean.rmsd += h.rmsd / static_cast<double>(triples.size());
      mean.velocity += h.velocity / static_cast<double>(triples.size());
      mean.edge += h.edge / static_cast<double>(triples.size());
    }
    for (std::size_t column : {1u, 2u}) {  // the table's units: cm, cm, mm/frame, %
      EXPECT_NEAR(r.table.get(kHdfRow, column, split), 100.0 * mean.hdf, 1e-8) << column;
      EXPECT_NEAR(r.table.get(kRmsdRow, column, split), 100.0 * mean.rmsd, 1e-8) << column;
      EXPECT_NEAR(r.table.get(kVelocityRow, column, split), 1000.0 * mean.velocity, 1e-8) << column;
      EXPECT_NEAR(r.table.get(kEdgeRow, column, split), 100.0 * mean.edge, 1e-8) << column;
    }
    EXPECT_GT(r.table.get(kRmsdRow, 1, split), 0.1);  // other bodies: at least a millimetre off
  }
  // The procedural body loads, so the contact rows are there.
  ASSERT_TRUE(protocol.parts().has_value());
  EXPECT_FALSE(std::isnan(r.table.get(kContactF1Row, 0, 0)));
  EXPECT_EQ(r.table.get(kContactF1Row, 0, 0), 1.0);
}

TEST(EvaluationProtocol, AFailingColumnFailsAloneWithANote) {
  EvaluationOptions o;
  o.pairs = 1;
  o.splits = {geometry::Split::kValidation};
  o.contacts = false;
  const EvaluationProtocol protocol(dataset(), o);
  ProtocolMethod broken{"broken", "no model", [] { throw ModelError("no such model"); }, motion_copy().transfer};
  const EvaluationResult r = protocol.run("T", {broken, motion_copy()});
  EXPECT_TRUE(r.failed);
  EXPECT_TRUE(std::isnan(r.table.get(kRmsdRow, 0, 0)));
  EXPECT_FALSE(std::isnan(r.table.get(kRmsdRow, 1, 0)));
  EXPECT_TRUE(std::isnan(r.table.get(kContactF1Row, 1, 0)));  // contacts off
  EXPECT_NE(r.table.markdown().find("broken (no model) failed: no such model"), std::string::npos);
}

TEST(EvaluationProtocol, FramesProgressTimesAndHeatMaps) {
  TempDir out;
  EvaluationOptions o;
  o.pairs = 2;
  o.frames = 4;
  o.heat_maps = out / "heat";
  o.heat_map_triples = 1;
  std::size_t calls = 0, last_total = 0;
  o.progress = [&](std::size_t done, std::size_t total, const std::string& label) {
    EXPECT_EQ(done, calls++);
    EXPECT_EQ(label, "timed");
    last_total = total;
  };
  const EvaluationProtocol protocol(dataset(), o);
  ProtocolMethod timed{"timed", "copy with times", {}, [](const TransferCase& c) {
                         EXPECT_EQ(c.motion.num_frames(), 4);
                         EXPECT_EQ(c.identity.num_vertices(), c.source_rest.num_vertices());
                         // Skewed times, so that the median (2.5 ms) and the mean (26.5 ms) differ.
                         return TransferPrediction{c.motion, {0.001, 0.002, 0.003, 0.1}};
                       }};
  const EvaluationResult r = protocol.run("T", {timed});
  EXPECT_EQ(calls, 4u);  // 2 triples x 2 splits
  EXPECT_EQ(last_total, 4u);
  EXPECT_NEAR(r.table.get(kTimeRow, 0, 0), 2.5, 1e-12);  // the median of the split's frames, in ms/frame
  int ply = 0, png = 0;
  for (const auto& f : std::filesystem::directory_iterator(out / "heat")) {
    ply += f.path().extension() == ".ply";
    png += f.path().extension() == ".png";
    EXPECT_NE(f.path().filename().string().find("_timed."), std::string::npos);
  }
  EXPECT_EQ(ply, 1);
  EXPECT_EQ(png, 1);
}

TEST(EvaluationProtocol, RefusesNoSplitAndNoPairs) {
  EvaluationOptions o;
  o.splits.clear();
  expect_error<InvalidInput>([&] { EvaluationProtocol(dataset(), o); }, {"split"});
  o = {};
  o.pairs = 0;
  expect_error<InvalidInput>([&] { EvaluationProtocol(dataset(), o); }, {"at least 1"});
}

}  // namespace
}  // namespace tstn::eval
