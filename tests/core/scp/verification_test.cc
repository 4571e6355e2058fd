// The pieces of the flight verification that need no optimizer run: the
// bank command through the nodes and the largest path-limit excess, against
// values computed by hand. (Verify() itself is exercised on the shipped
// benchmark in scp_test.cc and free_time_test.cc.)
#include "core/scp/verification.h"

#include <gtest/gtest.h>

namespace corridor::scp {
namespace {

TEST(BankCommandOf, PassesThroughEveryNodesBankAngle) {
  NodeTrajectory nodes;
  nodes.time_s = {0.0, 10.0, 30.0};
  for (const double bank_deg : {20.0, 40.0, -20.0}) {
    models::Vector7 x = models::Vector7::Zero();
    x[models::kSigma] = bank_deg * models::kDegToRad;
    nodes.x.push_back(x);
    nodes.u.push_back(0.0);
  }
  const plant::BankCommand c = BankCommandOf(nodes);
  EXPECT_NEAR(c.Evaluate(0.0).bank_deg, 20.0, 1e-12);
  EXPECT_NEAR(c.Evaluate(5.0).bank_deg, 30.0, 1e-12);  // halfway, 2 deg/s
  EXPECT_NEAR(c.Evaluate(5.0).rate_deg_s, 2.0, 1e-12);
  EXPECT_NEAR(c.Evaluate(20.0).bank_deg, 10.0, 1e-12);  // -3 deg/s from 40 deg
  EXPECT_NEAR(c.Evaluate(20.0).rate_deg_s, -3.0, 1e-12);
  EXPECT_NEAR(c.Evaluate(99.0).bank_deg, -20.0, 1e-12);
  EXPECT_EQ(c.time_s(), nodes.time_s);
}

TEST(LargestExcess, FractionOfEachLimitOrZeroWhenHeld) {
  mission::Limits limits;
  limits.heat_rate_W_m2 = 1e6;
  limits.dynamic_pressure_Pa = 2e4;
  limits.normal_load_g = 2.0;
  plant::Trajectory t;
  const double heat[3] = {0.5e6, 1.1e6, 0.9e6};
  const double pressure[3] = {1e4, 1.5e4, 2e4};
  const double load[3] = {2.5, 1.0, 3.0};
  for (int i = 0; i < 3; ++i) {
    models::PathValues p;
    p.heat_rate_W_m2 = heat[i];
    p.dynamic_pressure_Pa = pressure[i];
    p.normal_load_g = load[i];
    plant::FlightState s;
    s.time_s = i;
    t.Append(s, 0.0, p);
  }
  const PathExcess e = LargestExcess(t, limits);
  EXPECT_NEAR(e.heat_rate, 0.1, 1e-12);       // 1.1e6 / 1e6 - 1
  EXPECT_DOUBLE_EQ(e.dynamic_pressure, 0.0);  // reaches the limit, never above
  EXPECT_NEAR(e.normal_load, 0.5, 1e-12);     // 3.0 / 2.0 - 1
  EXPECT_EQ(LargestExcess(plant::Trajectory{}, limits).heat_rate, 0.0);
}

}  // namespace
}  // namespace corridor::scp
