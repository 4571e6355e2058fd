// Flight states and trajectories: the scaled 7-state computed by hand, the
// round trip, and the trajectory's columns against the samples appended.
#include "core/plant/trajectory.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <stdexcept>
#include <string>

namespace corridor::plant {
namespace {

using models::kDegToRad;

models::Scaling RoundPlanet() {
  models::Planet p;
  p.radius_m = 4.0e6;
  p.gravity_m_s2 = 10.0;
  return models::Scaling(p);
}

FlightState Sample(double t) {
  FlightState s;
  s.time_s = t;
  s.altitude_m = 80e3 - t;
  s.longitude_deg = 1.0 + t;
  s.latitude_deg = 2.0 + t;
  s.speed_m_s = 7000.0 - t;
  s.flight_path_deg = -1.0 - t;
  s.heading_deg = 45.0 + t;
  s.bank_deg = 30.0 + t;
  return s;
}

TEST(FlightState, ScaledStateByHand) {
  const models::Scaling s = RoundPlanet();
  FlightState f = Sample(0.0);
  f.altitude_m = 40e3;
  f.speed_m_s = 2000.0 * std::sqrt(10.0);  // one speed unit is sqrt(4e7) m/s
  const models::Vector7 x = f.ToScaled(s);
  EXPECT_DOUBLE_EQ(x[models::kR], 1.01);
  EXPECT_DOUBLE_EQ(x[models::kTheta], 1.0 * kDegToRad);
  EXPECT_DOUBLE_EQ(x[models::kPhi], 2.0 * kDegToRad);
  EXPECT_DOUBLE_EQ(x[models::kV], 1.0);
  EXPECT_DOUBLE_EQ(x[models::kGamma], -1.0 * kDegToRad);
  EXPECT_DOUBLE_EQ(x[models::kPsi], 45.0 * kDegToRad);
  EXPECT_DOUBLE_EQ(x[models::kSigma], 30.0 * kDegToRad);
  const FlightState back = FlightState::FromScaled(x, 12.5, s);
  EXPECT_EQ(back.time_s, 12.5);
  EXPECT_NEAR(back.altitude_m, f.altitude_m, 1e-6);
  EXPECT_NEAR(back.speed_m_s, f.speed_m_s, 1e-9);
  EXPECT_DOUBLE_EQ(back.heading_deg, f.heading_deg);
  EXPECT_DOUBLE_EQ(back.bank_deg, f.bank_deg);
}

TEST(Trajectory, AppendedSamplesComeBackByStateAndByColumn) {
  Trajectory t;
  for (int i = 0; i < 3; ++i) {
    models::PathValues p;
    p.heat_rate_W_m2 = 1e5 * i;
    p.dynamic_pressure_Pa = 1e3 * i;
    p.normal_load_g = 0.5 * i;
    t.Append(Sample(i), -0.25 * i, p);
  }
  ASSERT_EQ(t.size(), 3u);
  const FlightState s = t.StateAt(2);
  EXPECT_EQ(s.time_s, 2.0);
  EXPECT_EQ(s.altitude_m, 80e3 - 2.0);
  EXPECT_EQ(s.longitude_deg, 3.0);
  EXPECT_EQ(s.latitude_deg, 4.0);
  EXPECT_EQ(s.speed_m_s, 6998.0);
  EXPECT_EQ(s.flight_path_deg, -3.0);
  EXPECT_EQ(s.heading_deg, 47.0);
  EXPECT_EQ(s.bank_deg, 32.0);
  EXPECT_THROW(t.StateAt(3), std::out_of_range);
  // The twelve columns in contract order with their units, every one as
  // long as the trajectory and pointing at the members ColumnData() gives.
  const std::vector<Trajectory::Column> columns = t.Columns();
  const auto data = t.ColumnData();
  ASSERT_EQ(columns.size(), 12u);
  const char* names[12] = {
      "time_s",          "altitude_m",      "longitude_deg",       "latitude_deg",
      "speed_m_s",       "flight_path_deg", "heading_deg",         "bank_deg",
      "bank_rate_deg_s", "heat_rate_W_m2",  "dynamic_pressure_Pa", "normal_load_g"};
  std::set<std::string> units;
  for (std::size_t k = 0; k < 12; ++k) {
    EXPECT_STREQ(columns[k].name, names[k]);
    EXPECT_EQ(columns[k].values, data[k]);
    EXPECT_EQ(columns[k].values->size(), 3u);
    units.insert(columns[k].units);
  }
  EXPECT_EQ(units, (std::set<std::string>{"s", "m", "deg", "m/s", "deg/s", "W/m^2", "Pa", "g"}));
  EXPECT_EQ(t.bank_rate_deg_s[2], -0.5);
  EXPECT_EQ(t.heat_rate_W_m2[1], 1e5);
  EXPECT_EQ(t.dynamic_pressure_Pa[2], 2e3);
  EXPECT_EQ(t.normal_load_g[2], 1.0);
  t.Reserve(100);
  t.Clear();
  EXPECT_EQ(t.size(), 0u);
  for (const std::vector<double>* v : t.ColumnData()) EXPECT_TRUE(v->empty());
}

}  // namespace
}  // namespace corridor::plant
