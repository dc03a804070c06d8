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

TEST(EvaluationProtocol, TheTruthScoresZeroAndTheTableIsTheMeanOfTheCases) {
  EvaluationOptions o;
  o.pairs = 3;
  const EvaluationProtocol protocol(dataset(), o);
  ProtocolMethod truth{"truth", "truth", {}, {}};
  const EvaluationResult r = protocol.run("T", {truth, motion_copy()});
  EXPECT_FALSE(r.failed);
  for (std::size_t split = 0; split < 2; ++split) {
    EXPECT_EQ(r.table.get(kRmsdRow, 0, split), 0.0);
    EXPECT_EQ(r.table.get(kHdfRow, 0, split), 0.0);
    EXPECT_EQ(r.table.get(kVelocityRow, 0, split), 0.0);
    EXPECT_GT(r.table.get(kEdgeRow, 0, split), 0.0);  // the truth's own stretch against the rest pose
    EXPECT_TRUE(std::isnan(r.table.get(kTimeRow, 0, split)));  // the truth takes no time
    // The oracle: the copy column is the mean of sequence_metrics over the protocol's own triples.
    double rmsd = 0;
    const auto& triples = protocol.triples(split);
    for (const Triple& t : triples) {
      const auto& d = protocol.dataset();
      rmsd += sequence_metrics(d.sequence(t.target, t.motion), d.sequence(t.source, t.motion), d.rest_mesh(t.target)).rmsd;
    }
    EXPECT_NEAR(r.table.get(kRmsdRow, 1, split), 100.0 * rmsd / static_cast<double>(triples.size()), 1e-9);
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
                         return TransferPrediction{c.motion, std::vector<double>(4, 0.002)};
                       }};
  const EvaluationResult r = protocol.run("T", {timed});
  EXPECT_EQ(calls, 4u);  // 2 triples x 2 splits
  EXPECT_EQ(last_total, 4u);
  EXPECT_NEAR(r.table.get(kTimeRow, 0, 0), 2.0, 1e-12);  // the median, in ms/frame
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
