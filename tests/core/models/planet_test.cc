// The nondimensionalization of a planet: R0, sqrt(R0 g0) and sqrt(R0 / g0)
// computed by hand for a planet with round numbers, and the conversions as
// inverse pairs.
#include "core/models/planet.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/common/error.h"

namespace corridor::models {
namespace {

TEST(Scaling, UnitsOfARoundPlanet) {
  Planet p;
  p.radius_m = 4.0e6;
  p.gravity_m_s2 = 10.0;
  p.rotation_rate_rad_s = 1e-4;
  const Scaling s(p);
  EXPECT_DOUBLE_EQ(s.length_m(), 4.0e6);
  EXPECT_DOUBLE_EQ(s.speed_m_s(), 2.0e3 * std::sqrt(10.0));  // sqrt(4e7)
  EXPECT_DOUBLE_EQ(s.time_s(), 200.0 * std::sqrt(10.0));     // sqrt(4e5)
  EXPECT_DOUBLE_EQ(s.acceleration_m_s2(), 10.0);
  EXPECT_DOUBLE_EQ(s.rotation_rate(), 1e-4 * 200.0 * std::sqrt(10.0));
  // 40 km altitude is r = 1.01 radii; 6.3246 km/s is one speed unit.
  EXPECT_DOUBLE_EQ(s.RadiusFromAltitude(40e3), 1.01);
  EXPECT_NEAR(s.AltitudeFromRadius(1.01), 40e3, 1e-6);
  EXPECT_DOUBLE_EQ(s.SpeedToScaled(s.speed_m_s()), 1.0);
  EXPECT_DOUBLE_EQ(s.SpeedToSi(0.5), 0.5 * s.speed_m_s());
  EXPECT_DOUBLE_EQ(s.TimeToScaled(s.time_s() * 3.0), 3.0);
  EXPECT_DOUBLE_EQ(s.TimeToSi(3.0), s.time_s() * 3.0);
}

TEST(Scaling, DefaultPlanetIsTheBenchmarksEarth) {
  const Scaling s{Planet{}};
  // R0 = 6378 km, g0 = 9.81 m/s^2: 7910.005 m/s and 806.321 s.
  EXPECT_NEAR(s.speed_m_s(), 7910.005, 1e-3);
  EXPECT_NEAR(s.time_s(), 806.321, 1e-3);
}

TEST(Planet, ValidateRejectsNonPhysicalValues) {
  EXPECT_NO_THROW(Planet{}.Validate());
  Planet p;
  p.radius_m = 0.0;
  EXPECT_THROW(p.Validate(), ApiError);
  EXPECT_THROW(Scaling{p}, ApiError);
  p = Planet{};
  p.gravity_m_s2 = -9.81;
  EXPECT_THROW(p.Validate(), ApiError);
  p = Planet{};
  p.rotation_rate_rad_s = std::numeric_limits<double>::infinity();
  EXPECT_THROW(p.Validate(), ApiError);
  p.rotation_rate_rad_s = 0.0;  // a non-rotating planet is valid
  EXPECT_NO_THROW(p.Validate());
}

}  // namespace
}  // namespace corridor::models
