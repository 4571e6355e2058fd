// Open-loop guidance: one cycle over the whole flight, and a trial that is
// the plant's own flight under the fixed command (a second method: plant::Fly
// called directly), whatever the dispersed environment.
#include "core/guidance/open_loop.h"

#include <gtest/gtest.h>

#include <memory>
#include <string>

namespace corridor::guidance {
namespace {

const std::string kMission = std::string(CORRIDOR_SOURCE_DIR) + "/configs/missions/rlv-entry.yaml";

TEST(OpenLoopGuidance, OneCycleOverTheFlight) {
  const mission::Mission m = mission::LoadMission(kMission);
  const auto model = std::make_shared<const models::EntryModel>(m.model);
  const OpenLoopGuidance g(m, model, plant::BankCommand::Constant(40.0));
  TrialSetup setup;
  setup.initial_state = m.entry;
  const CycleSchedule s = g.Schedule(setup);
  EXPECT_EQ(s.cycles, 1);
  EXPECT_EQ(s.final_time_s, m.PlantEndTime_s());
}

TEST(OpenLoopGuidance, FliesThePlantUnderTheFixedCommand) {
  const mission::Mission m = mission::LoadMission(kMission);
  const auto model = std::make_shared<const models::EntryModel>(m.model);
  const plant::BankCommand command({0.0, 300.0, 900.0}, {20.0, 50.0, 30.0});
  const OpenLoopGuidance g(m, model, command);
  TrialSetup setup;
  setup.initial_state = m.entry;
  setup.initial_state.speed_m_s += 15.0;
  setup.environment.density_multiplier = 1.04;
  setup.environment.lift_multiplier = 0.97;
  const TrialOutcome o = g.Fly(setup);
  ASSERT_EQ(o.status, TrialStatus::kOk) << o.failure_reason;
  const plant::FlightSummary direct = plant::Fly(*model, setup.environment, m.plant,
                                                 setup.initial_state, command, m.PlantEndTime_s());
  const plant::FlightState& a = o.report.flight.final_state;
  const plant::FlightState& b = direct.final_state;
  EXPECT_NEAR(a.time_s, b.time_s, 1e-6);
  EXPECT_NEAR(a.altitude_m, b.altitude_m, 1e-3);
  EXPECT_NEAR(a.longitude_deg, b.longitude_deg, 1e-8);
  EXPECT_NEAR(a.latitude_deg, b.latitude_deg, 1e-8);
  EXPECT_NEAR(a.speed_m_s, b.speed_m_s, 1e-4);
  EXPECT_NEAR(a.bank_deg, b.bank_deg, 1e-8);
  EXPECT_NEAR(o.report.flight.heat_rate_W_m2.value, direct.heat_rate_W_m2.value, 1e-3);
  EXPECT_TRUE(o.cycles.empty());  // open loop keeps no cycle records
  EXPECT_EQ(o.solver_calls, 0);
}

}  // namespace
}  // namespace corridor::guidance
