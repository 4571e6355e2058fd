// Tests of core/guidance/guidance.cc: open-loop guidance and the full-lift-up
// bounds recorded with every trial.
#include "core/guidance/guidance.h"

#include "core/guidance/open_loop.h"

#include <gtest/gtest.h>

#include <cmath>

namespace corridor::guidance {
namespace {

const std::string kMission = std::string(CORRIDOR_SOURCE_DIR) + "/configs/missions/rlv-entry.yaml";

TEST(FlyLiftUp, MatchesAnOpenLoopBankZeroFlight) {
  const mission::Mission m = mission::LoadMission(kMission);
  const auto model = std::make_shared<const models::EntryModel>(m.model);
  TrialSetup setup;
  setup.initial_state = m.entry;
  const LiftUpBounds b = FlyLiftUp(m, m.target, *model, setup);
  // The same flight through the open-loop law, its range worked out here.
  const OpenLoopGuidance open(m, model, plant::BankCommand::Constant(0.0));
  const TrialOutcome o = open.Fly(setup);
  EXPECT_DOUBLE_EQ(b.margin_heat_rate, o.report.margin_heat_rate);
  EXPECT_DOUBLE_EQ(o.lift_up.margin_heat_rate, b.margin_heat_rate);
  const plant::FlightState& f = o.report.flight.final_state;
  const double r = m.model.planet.radius_m, d = M_PI / 180.0;
  auto arc = [&](double lon_deg, double lat_deg) {  // spherical law of cosines from (0, 0)
    return r * std::acos(std::cos(lat_deg * d) * std::cos(lon_deg * d));
  };
  ASSERT_EQ(m.entry.longitude_deg, 0.0);
  ASSERT_EQ(m.entry.latitude_deg, 0.0);
  EXPECT_NEAR(
      b.range_margin_m,
      arc(f.longitude_deg, f.latitude_deg) - arc(m.target.longitude_deg, m.target.latitude_deg),
      1.0);
  // The benchmark's facts: full lift up peaks at about 1513.7 kW/m^2 (a
  // 0.4 % margin on 1520), and the nominal target lies within its range.
  EXPECT_NEAR(b.margin_heat_rate, 1.0 - 1513.7e3 / 1520e3, 1e-3);
  EXPECT_GT(b.range_margin_m, 100e3);
}

TEST(FlyLiftUp, ALiftDeficitShortensTheReachAndRaisesTheHeatPulse) {
  const mission::Mission m = mission::LoadMission(kMission);
  const models::EntryModel model(m.model);
  TrialSetup nominal;
  nominal.initial_state = m.entry;
  TrialSetup short_of_lift = nominal;
  short_of_lift.environment.lift_multiplier = 0.92;
  const LiftUpBounds a = FlyLiftUp(m, m.target, model, nominal);
  const LiftUpBounds b = FlyLiftUp(m, m.target, model, short_of_lift);
  EXPECT_LT(b.range_margin_m, a.range_margin_m - 100e3);
  EXPECT_LT(b.margin_heat_rate, a.margin_heat_rate);
  // With 8 % less lift the nominal target is out of reach.
  EXPECT_LT(b.range_margin_m, 0.0);
}

}  // namespace
}  // namespace corridor::guidance
