// Tests of cli/flight_json.cc: the contract's JSON flight summary and the
// terminal text of one flight, built from a flight report whose every value
// is chosen here, so that each key and each printed figure is checked
// against the value it must carry (architecture.md, "JSON summary of one
// flight"). The heat load in the seed's unit is checked against its closed
// form, J/m^2 / 1e3 / sqrt(R0 / g0).
#include "cli/flight_json.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/mission/mission.h"
#include "tests/cli/cli_test_util.h"

namespace corridor::cli {
namespace {

plant::FlightState FinalState() {
  plant::FlightState f;
  f.time_s = 1600.25;
  f.altitude_m = 25123.4;
  f.longitude_deg = 12.3456789;
  f.latitude_deg = 70.1234567;
  f.speed_m_s = 901.234;
  f.flight_path_deg = -1.23456;
  f.heading_deg = 88.76543;
  f.bank_deg = -42.5;
  return f;
}

mission::FlightReport Report() {
  mission::FlightReport r;
  r.flight.termination = plant::Termination::kFinalTime;
  r.flight.final_state = FinalState();
  r.flight.heat_rate_W_m2 = {1.5e6, 223.5};
  r.flight.dynamic_pressure_Pa = {12345.6, 410.0};
  r.flight.normal_load_g = {2.2345, 420.5};
  r.flight.heat_load_J_m2 = 3.5e8;
  r.flight.steps = 1234;
  r.flight.rhs_evaluations = 5678;
  r.miss_distance_m = 4321.5;
  r.altitude_error_m = 123.4;
  r.flight_path_error_deg = -0.5;
  r.heading_error_deg = 1.25;
  r.margin_heat_rate = 0.0132;
  r.margin_dynamic_pressure = 0.1;
  r.margin_normal_load = -0.02;
  return r;
}

const mission::Mission& ShippedMission() {
  static const mission::Mission m = mission::LoadMission(test::MissionPath());
  return m;
}

TEST(FlightJson, StateJsonHoldsEveryStateField) {
  const plant::FlightState f = FinalState();
  const nlohmann::json j = StateJson(f);
  EXPECT_EQ(j.size(), 8u);
  EXPECT_EQ(j.at("time_s").get<double>(), f.time_s);
  EXPECT_EQ(j.at("altitude_m").get<double>(), f.altitude_m);
  EXPECT_EQ(j.at("longitude_deg").get<double>(), f.longitude_deg);
  EXPECT_EQ(j.at("latitude_deg").get<double>(), f.latitude_deg);
  EXPECT_EQ(j.at("speed_m_s").get<double>(), f.speed_m_s);
  EXPECT_EQ(j.at("flight_path_deg").get<double>(), f.flight_path_deg);
  EXPECT_EQ(j.at("heading_deg").get<double>(), f.heading_deg);
  EXPECT_EQ(j.at("bank_deg").get<double>(), f.bank_deg);
  // A round trip through the text keeps every value.
  EXPECT_EQ(nlohmann::json::parse(j.dump()), j);
}

TEST(FlightJson, FlightJsonCarriesTheReportValues) {
  const mission::Mission& m = ShippedMission();
  const mission::FlightReport r = Report();
  const nlohmann::json j = FlightJson(m, r);
  test::ExpectFiniteNumbers(j, {"/final/time_s", "/peaks/heat_rate_W_m2", "/heat_load_J_m2"});
  EXPECT_EQ(j.at("status"), "final_time");
  EXPECT_FALSE(j.contains("message"));
  EXPECT_EQ(j.at("final"), StateJson(r.flight.final_state));
  EXPECT_EQ(j.at("/peaks/heat_rate_W_m2"_json_pointer).get<double>(), 1.5e6);
  EXPECT_EQ(j.at("/peaks/dynamic_pressure_Pa"_json_pointer).get<double>(), 12345.6);
  EXPECT_EQ(j.at("/peaks/normal_load_g"_json_pointer).get<double>(), 2.2345);
  EXPECT_EQ(j.at("/peak_times_s/heat_rate"_json_pointer).get<double>(), 223.5);
  EXPECT_EQ(j.at("/peak_times_s/dynamic_pressure"_json_pointer).get<double>(), 410.0);
  EXPECT_EQ(j.at("/peak_times_s/normal_load"_json_pointer).get<double>(), 420.5);
  EXPECT_EQ(j.at("heat_load_J_m2").get<double>(), 3.5e8);
  // The seed's unit: kW/m^2 integrated over the dimensionless time
  // sqrt(R0 / g0) (R0 = 6378 km, g0 = 9.81 m/s^2 in the shipped mission).
  const double time_unit_s = std::sqrt(6378.0e3 / 9.81);
  EXPECT_NEAR(j.at("heat_load_seed_units").get<double>(), 3.5e8 / 1e3 / time_unit_s, 1e-9);
  EXPECT_EQ(j.at("miss_distance_m").get<double>(), 4321.5);
  EXPECT_EQ(j.at("/terminal_errors/altitude_m"_json_pointer).get<double>(), 123.4);
  EXPECT_EQ(j.at("/terminal_errors/flight_path_deg"_json_pointer).get<double>(), -0.5);
  EXPECT_EQ(j.at("/terminal_errors/heading_deg"_json_pointer).get<double>(), 1.25);
  EXPECT_EQ(j.at("/margins/heat_rate"_json_pointer).get<double>(), 0.0132);
  EXPECT_EQ(j.at("/margins/dynamic_pressure"_json_pointer).get<double>(), 0.1);
  EXPECT_EQ(j.at("/margins/normal_load"_json_pointer).get<double>(), -0.02);
  EXPECT_EQ(j.at("/integrator/steps"_json_pointer).get<long>(), 1234);
  EXPECT_EQ(j.at("/integrator/rhs_evaluations"_json_pointer).get<long>(), 5678);
}

TEST(FlightJson, AFailedFlightCarriesItsMessage) {
  mission::FlightReport r = Report();
  r.flight.termination = plant::Termination::kFailed;
  r.flight.message = "CVODE: too much work";
  const nlohmann::json j = FlightJson(ShippedMission(), r);
  EXPECT_EQ(j.at("status"), "integrator_failure");  // plant::ToString(kFailed)
  EXPECT_EQ(j.at("message"), "CVODE: too much work");
  EXPECT_NE(FlightText(ShippedMission(), r).find("message          CVODE: too much work\n"),
            std::string::npos);
}

TEST(FlightJson, WithoutAPlanetRadiusTheSeedUnitIsTheSecond) {
  mission::Mission m = ShippedMission();
  m.model.planet.radius_m = 0.0;
  EXPECT_DOUBLE_EQ(FlightJson(m, Report()).at("heat_load_seed_units").get<double>(), 3.5e5);
}

TEST(FlightJson, FlightTextPrintsEveryFigureWithItsLimit) {
  const mission::Mission& m = ShippedMission();
  // The shipped mission's target and limits, as its file gives them.
  ASSERT_EQ(m.limits.heat_rate_W_m2, 1.52e6);
  ASSERT_EQ(m.limits.dynamic_pressure_Pa, 18000.0);
  ASSERT_EQ(m.limits.normal_load_g, 2.5);
  const std::string t = FlightText(m, Report());
  const std::string target = fmt::format("(target {:.1f} m)", m.target.altitude_m);
  const std::string expected =
      "termination      final_time\n"
      "final time       1600.250 s\n"
      "final altitude   25123.4 m " +
      target +
      "\n"
      "final lon/lat    12.3457 / 70.1235 deg " +
      fmt::format("(target {:.4f} / {:.4f})", m.target.longitude_deg, m.target.latitude_deg) +
      "\n"
      "final speed      901.23 m/s\n"
      "final gamma/psi  -1.2346 / 88.7654 deg\n"
      "miss distance    4321.5 m\n"
      "peak heat rate   1500.00 kW/m^2 at 223.5 s (limit 1520.0, margin +0.0132)\n"
      "peak dyn. press. 12345.6 Pa at 410.0 s (limit 18000.0, margin +0.1000)\n"
      "peak normal load 2.2345 g at 420.5 s (limit 2.50, margin -0.0200)\n"
      "heat load        3.500000e+08 J/m^2\n";
  EXPECT_EQ(t, expected);
}

}  // namespace
}  // namespace corridor::cli
