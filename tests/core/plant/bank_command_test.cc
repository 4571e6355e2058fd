// The piecewise-linear bank command against values computed by hand from its
// breakpoints.
#include "core/plant/bank_command.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/common/error.h"

namespace corridor::plant {
namespace {

// Breakpoints (100 s, 10 deg), (200 s, 30 deg), (400 s, -10 deg): slopes
// 0.2 deg/s and -0.2 deg/s.
BankCommand ThreePoints() { return BankCommand({100.0, 200.0, 400.0}, {10.0, 30.0, -10.0}); }

TEST(BankCommand, InterpolatesBetweenBreakpointsAndHoldsOutside) {
  const BankCommand c = ThreePoints();
  EXPECT_DOUBLE_EQ(c.Evaluate(150.0).bank_deg, 20.0);
  EXPECT_DOUBLE_EQ(c.Evaluate(150.0).rate_deg_s, 0.2);
  EXPECT_DOUBLE_EQ(c.Evaluate(300.0).bank_deg, 10.0);
  EXPECT_DOUBLE_EQ(c.Evaluate(300.0).rate_deg_s, -0.2);
  // Held before the first and after the last breakpoint, with zero slope.
  EXPECT_DOUBLE_EQ(c.Evaluate(0.0).bank_deg, 10.0);
  EXPECT_DOUBLE_EQ(c.Evaluate(0.0).rate_deg_s, 0.0);
  EXPECT_DOUBLE_EQ(c.Evaluate(1e4).bank_deg, -10.0);
  EXPECT_DOUBLE_EQ(c.Evaluate(1e4).rate_deg_s, 0.0);
  // At a breakpoint: its value and the slope that follows it.
  EXPECT_DOUBLE_EQ(c.Evaluate(200.0).bank_deg, 30.0);
  EXPECT_DOUBLE_EQ(c.Evaluate(200.0).rate_deg_s, -0.2);
  EXPECT_DOUBLE_EQ(c.Evaluate(100.0).rate_deg_s, 0.2);
}

TEST(BankCommand, ConstantIsOneBreakpoint) {
  const BankCommand c = BankCommand::Constant(-42.0);
  for (const double t : {-1.0, 0.0, 500.0}) {
    EXPECT_DOUBLE_EQ(c.Evaluate(t).bank_deg, -42.0);
    EXPECT_DOUBLE_EQ(c.Evaluate(t).rate_deg_s, 0.0);
  }
  EXPECT_EQ(c.time_s().size(), 1u);
  EXPECT_EQ(c.NextBreakpointAfter(0.0), std::numeric_limits<double>::infinity());
}

TEST(BankCommand, NextBreakpointIsStrictlyAfter) {
  const BankCommand c = ThreePoints();
  EXPECT_DOUBLE_EQ(c.NextBreakpointAfter(0.0), 100.0);
  EXPECT_DOUBLE_EQ(c.NextBreakpointAfter(100.0), 200.0);
  EXPECT_DOUBLE_EQ(c.NextBreakpointAfter(399.0), 400.0);
  EXPECT_EQ(c.NextBreakpointAfter(400.0), std::numeric_limits<double>::infinity());
}

TEST(BankCommand, RejectsBadBreakpoints) {
  EXPECT_THROW(BankCommand({}, {}), ApiError);
  EXPECT_THROW(BankCommand({0.0, 1.0}, {5.0}), ApiError);
  EXPECT_THROW(BankCommand({0.0, 1.0, 1.0}, {5.0, 6.0, 7.0}), ApiError);
  EXPECT_THROW(BankCommand({0.0, 1.0}, {5.0, std::nan("")}), ApiError);
}

}  // namespace
}  // namespace corridor::plant
