// The registry's metadata and the evaluation protocol over registered methods.
#include <gtest/gtest.h>

#include <cmath>

#include "small_dataset.h"
#include "test_support.h"
#include "tstn/geometry/core/error.h"
#include "tstn/geometry/dataset/dataset.h"
#include "tstn/methods/evaluate_methods.h"
#include "tstn/methods/registry.h"

namespace tstn {
namespace {
using test::expect_error;

TEST(Registry, MetadataAgreesWithTheMethodsThemselves) {
  ASSERT_EQ(registered_methods().size(), method_names().size());
  for (const MethodInfo& info : registered_methods()) {
    EXPECT_EQ(&method_info(info.name), &method_info(info.name));
    const TransferMethod::Ptr m = create_method(info.name);
    EXPECT_EQ(m->name(), info.name);
    EXPECT_EQ(m->needs_source_rest(), info.needs_source_rest) << info.name;
    EXPECT_EQ(m->needs_rest_identity(), info.needs_rest_identity) << info.name;
    EXPECT_FALSE(info.summary.empty());
    if (info.has_default_model) {
      EXPECT_TRUE(info.is_network) << info.name;
    }
  }
  EXPECT_TRUE(method_info("tstn").is_network);
  EXPECT_TRUE(method_info("npt").is_network);
  EXPECT_FALSE(method_info("dt").is_network);
  EXPECT_TRUE(method_info("cpst").needs_body_parts);
  EXPECT_EQ(method_name_list(), "tstn, npt, dt, cpst, pose-copy, identity-copy");
  expect_error<InvalidInput>([] { method_info("magic"); }, {"unknown method \"magic\"", "tstn, npt, dt, cpst"});
}

TEST(MethodSpecs, LabelsNamesAndModels) {
  const MethodSpec plain = parse_method_spec("dt");
  EXPECT_EQ(plain.label, "dt");
  EXPECT_EQ(plain.spec, "dt");
  const MethodSpec model = parse_method_spec("tstn:m.pt");
  EXPECT_EQ(model.label, "tstn");
  EXPECT_EQ(model.spec, "tstn:m.pt");
  const MethodSpec labelled = parse_method_spec("T=4=tstn:t4.pt");  // a label holding '='
  EXPECT_EQ(labelled.label, "T=4");
  EXPECT_EQ(labelled.spec, "tstn:t4.pt");
  EXPECT_EQ(parse_method_spec("ref=truth").spec, "truth");
  expect_error<InvalidInput>([] { parse_method_spec("x=magic"); }, {"LABEL=NAME", "tstn, npt, dt, cpst, pose-copy, identity-copy"});
  std::vector<std::string> defaults;
  for (const auto& s : default_method_specs()) defaults.push_back(s.spec);
  EXPECT_EQ(defaults, (std::vector<std::string>{"tstn", "dt", "cpst", "pose-copy", "identity-copy"}));
}

TEST(EvaluateMethods, DeformationTransferBeatsTheTruthsOwnRowsItCanAndGetsTheSourceRest) {
  test::TempDir dir;
  const geometry::DatasetPlanOptions plan = test::small_plan(2, 2, {"squat"}, 4);
  geometry::generate_dataset(geometry::plan_dataset(plan), dir / "ds");
  eval::EvaluationOptions o;
  o.pairs = 2;
  const eval::EvaluationProtocol protocol(dir / "ds", o);
  const auto r = evaluate_methods(protocol, "T", {parse_method_spec("truth"), parse_method_spec("dt"),
                                                 parse_method_spec("cpst"), parse_method_spec("npt:missing.pt")});
  EXPECT_TRUE(r.failed);  // npt without a model file
  EXPECT_TRUE(std::isnan(r.table.get(eval::kRmsdRow, 3, 0)));
  for (std::size_t split = 0; split < 2; ++split) {
    EXPECT_EQ(r.table.get(eval::kRmsdRow, 0, split), 0.0);
    // Without dynamics the truth is skinning alone, which deformation transfer nearly reproduces.
    const double dt = r.table.get(eval::kRmsdRow, 1, split);
    EXPECT_GT(dt, 0.0);
    EXPECT_LT(dt, 2.0);  // cm
    EXPECT_FALSE(std::isnan(r.table.get(eval::kRmsdRow, 2, split)));  // cpst got the protocol's body parts
    EXPECT_GE(r.table.get(eval::kTimeRow, 1, split), 0.0);
    // The yardsticks are added to every table: copying the pose keeps the source's shape, which
    // deformation transfer replaces.
    ASSERT_EQ(r.table.methods().size(), 6u);
    EXPECT_GT(r.table.get(eval::kRmsdRow, 4, split), dt);
    EXPECT_LT(r.table.get(eval::kRmsdRow, 2, split), r.table.get(eval::kRmsdRow, 4, split));  // cpst too
    EXPECT_GT(r.table.get(eval::kRmsdRow, 5, split), 0.0);
  }
}

}  // namespace
}  // namespace tstn
