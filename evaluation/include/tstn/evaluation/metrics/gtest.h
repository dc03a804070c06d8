// GoogleTest assertions for geometry regression tests in downstream projects:
//   EXPECT_MESH_NEAR(a, b, tolerance)      a, b  geometry::Mesh or geometry::Vertices
//   EXPECT_SEQUENCE_NEAR(a, b, tolerance)  a, b  geometry::MeshSequence
// pass when the worst-frame vertex Hausdorff distance and RMSD are within `tolerance` metres, and
// fail with the figures and the worst frame. ASSERT_ forms stop the test. Header-only; include it
// after <gtest/gtest.h> and link tstn::evaluation_metrics.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "tstn/evaluation/metrics/compare.h"
#include "tstn/geometry/core/error.h"

namespace tstn::eval::testing {

inline ::testing::AssertionResult near_result(const char* a_expr, const char* b_expr, const char* tol_expr,
                                              const Comparison& c, double tolerance) {
  Tolerances t;
  t.max_hausdorff = tolerance;
  if (c.corresponding) t.max_rmsd = tolerance;
  const auto over = exceeded(c, t);
  if (over.empty()) return ::testing::AssertionSuccess();
  auto failure = ::testing::AssertionFailure();
  failure << a_expr << " and " << b_expr << " differ by more than " << tol_expr << " (" << tolerance << " m): ";
  for (std::size_t i = 0; i < over.size(); ++i) failure << (i ? "; " : "") << over[i];
  return failure << "\n  " << summary(c);
}

inline ::testing::AssertionResult mesh_near(const char* a_expr, const char* b_expr, const char* tol_expr,
                                            const geometry::Mesh& a, const geometry::Mesh& b, double tolerance) {
  try {
    return near_result(a_expr, b_expr, tol_expr, compare(a, b), tolerance);
  } catch (const Error& e) {
    return ::testing::AssertionFailure() << a_expr << " and " << b_expr << " cannot be compared: " << e.what();
  }
}

inline ::testing::AssertionResult mesh_near(const char* a_expr, const char* b_expr, const char* tol_expr,
                                            const geometry::Vertices& a, const geometry::Vertices& b, double tolerance) {
  return mesh_near(a_expr, b_expr, tol_expr, geometry::Mesh{a, {}}, geometry::Mesh{b, {}}, tolerance);
}

inline ::testing::AssertionResult sequence_near(const char* a_expr, const char* b_expr, const char* tol_expr,
                                                const geometry::MeshSequence& a, const geometry::MeshSequence& b,
                                                double tolerance) {
  try {
    return near_result(a_expr, b_expr, tol_expr, compare(a, b), tolerance);
  } catch (const Error& e) {
    return ::testing::AssertionFailure() << a_expr << " and " << b_expr << " cannot be compared: " << e.what();
  }
}

}  // namespace tstn::eval::testing

#define EXPECT_MESH_NEAR(a, b, tolerance) EXPECT_PRED_FORMAT3(::tstn::eval::testing::mesh_near, a, b, tolerance)
#define ASSERT_MESH_NEAR(a, b, tolerance) ASSERT_PRED_FORMAT3(::tstn::eval::testing::mesh_near, a, b, tolerance)
#define EXPECT_SEQUENCE_NEAR(a, b, tolerance) EXPECT_PRED_FORMAT3(::tstn::eval::testing::sequence_near, a, b, tolerance)
#define ASSERT_SEQUENCE_NEAR(a, b, tolerance) ASSERT_PRED_FORMAT3(::tstn::eval::testing::sequence_near, a, b, tolerance)
