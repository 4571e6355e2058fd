// Tests of core/models/aerodynamics.cc: the benchmark schedule and fits.
#include "core/models/aerodynamics.h"

#include <gtest/gtest.h>

namespace corridor::models {
namespace {

TEST(AeroModel, HighSpeedAngleOfAttackAndCoefficients) {
  const AeroModel aero;
  const AeroCoefficients c = aero.Evaluate(7000.0);
  EXPECT_DOUBLE_EQ(c.alpha_deg, 40.0);
  // CL = -0.041065 + 0.016292*40 + 0.0002602*1600 = 1.026935
  EXPECT_NEAR(c.lift, 1.026935, 1e-12);
  EXPECT_NEAR(c.drag, 0.080505 - 0.03026 * 1.026935 + 0.86495 * 1.026935 * 1.026935, 1e-12);
  EXPECT_EQ(c.lift_speed_gradient, 0.0);
}

TEST(AeroModel, LowSpeedSchedule) {
  const AeroModel aero;
  // At V = 4570 - 340 m/s: alpha = 40 - 0.20705.
  EXPECT_NEAR(aero.Evaluate(4230.0).alpha_deg, 40.0 - 0.20705, 1e-12);
  EXPECT_NEAR(aero.Evaluate(4570.0 - 3.0 * 340.0).alpha_deg, 40.0 - 9.0 * 0.20705, 1e-12);
}

TEST(AeroModel, SpeedGradientsMatchFiniteDifferences) {
  const AeroModel aero;
  for (double v = 400.0; v < 4560.0; v += 97.0) {
    const double h = 1e-3;
    const AeroCoefficients plus = aero.Evaluate(v + h), minus = aero.Evaluate(v - h);
    const AeroCoefficients c = aero.Evaluate(v);
    EXPECT_NEAR(c.lift_speed_gradient, (plus.lift - minus.lift) / (2 * h), 1e-9);
    EXPECT_NEAR(c.drag_speed_gradient, (plus.drag - minus.drag) / (2 * h), 1e-9);
  }
}

}  // namespace
}  // namespace corridor::models
