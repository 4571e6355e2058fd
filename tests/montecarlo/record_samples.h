#pragma once
// Trial records with a distinct value in every field, and a field-by-field
// comparison written against the members (not the record tables), for the
// record and store tests.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>

#include "montecarlo/record.h"

namespace corridor::montecarlo::testing {

inline guidance::CycleRecord SampleCycle(int k) {
  guidance::CycleRecord c;
  c.cycle = k;
  c.time_s = 80.0 * k + 0.125;
  c.reference_solve_s = 0.01 * (k + 1);
  c.reference_iterations = 10 + k;
  c.reference_status = k % 2 == 0 ? "" : "elastic_optimal";
  c.tracking_solve_s = 0.02 * (k + 1);
  c.tracking_iterations = 20 + k;
  c.tracking_status = "optimal_" + std::to_string(k);
  c.fallback = k % 2 == 1;
  c.lift_estimate = 0.9 + 0.0125 * k;
  c.drag_estimate = 1.1 - 0.0075 * k;
  return c;
}

// A record of trial `index` with `cycles` cycles and, when asked, a
// three-sample trajectory; every double differs from every other.
inline TrialRecord SampleRecord(std::int64_t index, int cycles, bool with_trajectory) {
  TrialRecord r;
  r.trial_index = index;
  r.status = static_cast<std::int32_t>(index % 5);
  r.failure_reason = r.status == 0 ? "" : "reason of trial " + std::to_string(index);
  for (std::size_t i = 0; i < TrialDoubleColumns().size(); ++i) {
    r.values.push_back(1000.0 * static_cast<double>(index) + static_cast<double>(i) + 0.25);
  }
  r.values[3] = std::nan("");  // a NaN column survives bit for bit
  r.solver_calls = static_cast<std::int32_t>(2 * index + 3);
  r.solver_failures = static_cast<std::int32_t>(index % 3);
  r.inputs = {static_cast<double>(index) + 0.5, -1.5, 2.5e-3, 1.01, 0.99, 1.02};
  for (int k = 0; k < cycles; ++k) r.cycles.push_back(SampleCycle(k));
  if (with_trajectory) {
    plant::Trajectory t;
    for (std::size_t col = 0; col < t.ColumnData().size(); ++col) {
      for (int s = 0; s < 3; ++s) {
        t.ColumnData()[col]->push_back(100.0 * static_cast<double>(col) + 10.0 * s + 0.5);
      }
    }
    r.trajectory = std::move(t);
  }
  return r;
}

inline bool SameBits(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

inline void ExpectSameRecord(const TrialRecord& a, const TrialRecord& b) {
  EXPECT_EQ(a.trial_index, b.trial_index);
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.failure_reason, b.failure_reason);
  ASSERT_EQ(a.values.size(), b.values.size());
  for (std::size_t i = 0; i < a.values.size(); ++i) {
    EXPECT_TRUE(SameBits(a.values[i], b.values[i])) << TrialDoubleColumns()[i].name;
  }
  EXPECT_EQ(a.solver_calls, b.solver_calls);
  EXPECT_EQ(a.solver_failures, b.solver_failures);
  EXPECT_EQ(a.inputs, b.inputs);
  ASSERT_EQ(a.cycles.size(), b.cycles.size());
  for (std::size_t k = 0; k < a.cycles.size(); ++k) {
    const guidance::CycleRecord& x = a.cycles[k];
    const guidance::CycleRecord& y = b.cycles[k];
    EXPECT_EQ(x.cycle, y.cycle) << k;
    EXPECT_EQ(x.time_s, y.time_s) << k;
    EXPECT_EQ(x.reference_solve_s, y.reference_solve_s) << k;
    EXPECT_EQ(x.reference_iterations, y.reference_iterations) << k;
    EXPECT_EQ(x.reference_status, y.reference_status) << k;
    EXPECT_EQ(x.tracking_solve_s, y.tracking_solve_s) << k;
    EXPECT_EQ(x.tracking_iterations, y.tracking_iterations) << k;
    EXPECT_EQ(x.tracking_status, y.tracking_status) << k;
    EXPECT_EQ(x.fallback, y.fallback) << k;
  }
  ASSERT_EQ(a.trajectory.has_value(), b.trajectory.has_value());
  if (a.trajectory) {
    const auto ca = a.trajectory->Columns();
    const auto cb = b.trajectory->Columns();
    ASSERT_EQ(ca.size(), cb.size());
    for (std::size_t i = 0; i < ca.size(); ++i) EXPECT_EQ(*ca[i].values, *cb[i].values) << i;
  }
}

}  // namespace corridor::montecarlo::testing
