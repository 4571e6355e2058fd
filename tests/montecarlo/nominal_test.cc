// The nominal trajectory of an open-loop campaign: the guidance flown from
// the undispersed entry state in the nominal environment, checked against
// plant::Fly of the same constant bank from the same state (a second method).
#include "montecarlo/nominal.h"

#include <gtest/gtest.h>

#include <string>

namespace corridor::montecarlo {
namespace {

TEST(NominalOf, OpenLoopIsThePlantsUndispersedFlight) {
  const CampaignConfig config =
      LoadCampaign(std::string(CORRIDOR_SOURCE_DIR) + "/configs/campaigns/quick.yaml");
  const auto guidance = MakeGuidance(config, config.mission);
  const NominalTrajectory n = NominalOf(config, *guidance);
  EXPECT_EQ(n.source, "nominal flight");
  ASSERT_GT(n.trajectory.size(), 10u);
  // quick.yaml flies a constant 40 deg bank.
  const models::EntryModel model(config.mission.model);
  plant::Trajectory direct;
  plant::Fly(model, {}, config.mission.plant, config.mission.entry,
             plant::BankCommand::Constant(40.0), config.mission.PlantEndTime_s(), &direct);
  ASSERT_EQ(n.trajectory.size(), direct.size());
  const plant::FlightState a = n.trajectory.StateAt(0);
  EXPECT_EQ(a.altitude_m, config.mission.entry.altitude_m);
  EXPECT_EQ(a.speed_m_s, config.mission.entry.speed_m_s);
  const std::size_t last = direct.size() - 1;
  EXPECT_NEAR(n.trajectory.altitude_m[last], direct.altitude_m[last], 1e-3);
  EXPECT_NEAR(n.trajectory.speed_m_s[last], direct.speed_m_s[last], 1e-4);
  EXPECT_NEAR(n.trajectory.longitude_deg[last], direct.longitude_deg[last], 1e-8);
  EXPECT_NEAR(n.trajectory.bank_deg[last], 40.0, 1e-9);
}

}  // namespace
}  // namespace corridor::montecarlo
