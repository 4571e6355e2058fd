// Tests of examples/plugins/fnpeg/fnpeg.cc, the example guidance plug-in,
// loaded as `corridor` loads it (core/guidance/plugin_law.cc) and flown by the
// trial loop on the benchmark mission. The references are independent of the
// law's code: the mission's target (a predictor-corrector that nulls the
// predicted range error must reach it on the nominal flight), the plant's own
// bank history (full lift up in the initial descent phase, as the settings
// ask) and the settings' documented ranges.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "core/common/error.h"
#include "core/guidance/registry.h"
#include "core/scp/scp.h"

namespace corridor::guidance {
namespace {

const std::string kMission = std::string(CORRIDOR_SOURCE_DIR) + "/configs/missions/rlv-entry.yaml";

std::string Library() {
  return (std::filesystem::path(CORRIDOR_BINARY).parent_path() / "plugins" / "libcorridor_fnpeg.so")
      .string();
}

class Fnpeg : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { mission_ = new mission::Mission(mission::LoadMission(kMission)); }
  static void TearDownTestSuite() {
    delete mission_;
    mission_ = nullptr;
  }
  // The law with `settings` (a JSON-style YAML mapping) and 40 cycles.
  static std::unique_ptr<Guidance> Law(const std::string& settings) {
    const std::string text = "guidance:\n  mode: plugin\n  library: " + Library() +
                             "\n  cycles: 40\n  settings: " + settings + "\n";
    const scp::ScpSettings optimizer;
    const GuidanceSpec spec =
        ParseGuidance(ConfigNode::LoadString(text, "campaign.yaml").Child("guidance"),
                      {*mission_, optimizer, "/"});
    return MakeGuidance(spec, *mission_);
  }
  static TrialSetup Nominal() {
    TrialSetup s;
    s.initial_state = mission_->entry;
    return s;
  }
  static mission::Mission* mission_;
};
mission::Mission* Fnpeg::mission_ = nullptr;

// On the nominal flight the corrector's range prediction is the flight (the
// host's model is the plant's, but for the actuator and the integrator), so
// the vehicle ends near the target; the trial loop records 40 cycles.
TEST_F(Fnpeg, TheNominalFlightReachesTheTarget) {
  const TrialOutcome o = Law("{final_bank_deg: 40}")->Fly(Nominal());
  ASSERT_EQ(o.status, TrialStatus::kOk) << o.failure_reason;
  EXPECT_EQ(o.cycles.size(), 40u);
  EXPECT_LT(o.report.miss_distance_m, 5e3);
  EXPECT_DOUBLE_EQ(o.trajectory.StateAt(o.trajectory.size() - 1).time_s, mission_->flight_time_s);
}

// Until the first heat pulse is past the bank is initial_bank_deg: 0 holds
// full lift up (the entry bank is 0, so the actuator never moves), 30 deg
// banks to 30 deg within the actuator's response.
TEST_F(Fnpeg, TheInitialDescentPhaseFliesTheInitialBank) {
  for (const double initial_deg : {0.0, 30.0}) {
    const TrialOutcome o =
        Law("{initial_bank_deg: " + std::to_string(initial_deg) + "}")->Fly(Nominal());
    ASSERT_EQ(o.status, TrialStatus::kOk) << o.failure_reason;
    bool checked = false;
    for (std::size_t i = 0; i < o.trajectory.size(); ++i) {
      const plant::FlightState x = o.trajectory.StateAt(i);
      if (x.time_s < 60.0 || x.time_s > 120.0) continue;  // before the pulse, the actuator settled
      EXPECT_NEAR(std::abs(x.bank_deg), initial_deg, 1e-3) << x.time_s;
      checked = true;
    }
    EXPECT_TRUE(checked);
  }
}

// Settings outside their documented ranges are refused before any trial:
// an input error naming the plug-in's settings.
TEST_F(Fnpeg, SettingsOutOfRangeAreAnInputError) {
  try {
    Law("{final_bank_deg: 120}");
    FAIL() << "final_bank_deg 120 accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "guidance.settings") << e.what();
    EXPECT_NE(std::string(e.what()).find("final_bank_deg"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace corridor::guidance
