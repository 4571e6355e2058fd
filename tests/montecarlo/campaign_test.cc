#include "montecarlo/campaign.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/common/error.h"
#include "core/guidance/open_loop.h"
#include "tests/montecarlo/test_util.h"

namespace corridor::montecarlo {
namespace {

using testing::CampaignText;
using testing::ScratchDir;
using testing::WriteCampaign;

TEST(Campaign, ShippedQuickCampaignParses) {
  const CampaignConfig c =
      LoadCampaign(std::string(CORRIDOR_SOURCE_DIR) + "/configs/campaigns/quick.yaml");
  EXPECT_EQ(c.guidance_mode, "open-loop");
  const auto& open = guidance::SettingsAs<guidance::OpenLoopSettings>(*c.guidance.settings);
  ASSERT_TRUE(open.bank_deg.has_value());
  EXPECT_DOUBLE_EQ(*open.bank_deg, 40.0);
  EXPECT_GE(c.trials, 50);
  EXPECT_LE(c.trials, 200);
  EXPECT_EQ(c.mission.name, "rlv-entry");
  EXPECT_EQ(c.dispersions.InputNames().size(), 9u);
  EXPECT_EQ(c.retention.mode, RetentionPolicy::Mode::kEvery);
  EXPECT_EQ(c.retention.every, 10);
}

TEST(Campaign, TrialSetupAppliesTheSampledInputs) {
  ScratchDir dir("setup");
  const CampaignConfig c = LoadCampaign(WriteCampaign(dir, "c.yaml", CampaignText(10)));
  const dispersions::TrialInputs in = c.dispersions.Sample(c.seed, 3, 10);
  const guidance::TrialSetup s = MakeTrialSetup(c, in);
  EXPECT_EQ(s.initial_state.altitude_m,
            c.mission.entry.altitude_m + in.values.at("initial_altitude_m"));
  EXPECT_EQ(s.initial_state.speed_m_s,
            c.mission.entry.speed_m_s + in.values.at("initial_speed_m_s"));
  EXPECT_EQ(s.initial_state.heading_deg, c.mission.entry.heading_deg);
  EXPECT_EQ(s.environment.density_multiplier, in.values.at("density"));
  EXPECT_EQ(s.environment.lift_multiplier, in.values.at("cl"));
  EXPECT_EQ(s.environment.drag_multiplier, in.values.at("cd"));
  EXPECT_NE(s.environment.lift_multiplier, 1.0);
  EXPECT_FALSE(static_cast<bool>(s.navigation_error));
}

TEST(Campaign, NavigationErrorComesFromTheTrialStream) {
  ScratchDir dir("nav");
  std::string text = CampaignText(10);
  text.replace(text.find("retention"), 0,
               "  navigation_altitude_m: {distribution: uniform, min: -50, max: 50}\n");
  const CampaignConfig c = LoadCampaign(WriteCampaign(dir, "c.yaml", text));
  const dispersions::TrialInputs in = c.dispersions.Sample(c.seed, 2, 10);
  const guidance::TrialSetup s = MakeTrialSetup(c, in);
  ASSERT_TRUE(static_cast<bool>(s.navigation_error));
  const guidance::StateError e = s.navigation_error(5);
  EXPECT_EQ(e[0], c.dispersions.NavigationError(c.seed, 2, 5).altitude_m);
  EXPECT_NE(e[0], 0.0);
  EXPECT_LE(std::abs(e[0]), 50.0);
  EXPECT_EQ(e[3], 0.0);
}

// Asserts that parsing `text` throws InputError on `line` naming `field`.
void ExpectInputError(const std::string& text, int line, const std::string& field) {
  ScratchDir dir("bad");
  const std::string path = WriteCampaign(dir, "c.yaml", text);
  try {
    LoadCampaign(path);
    FAIL() << "no error for field " << field;
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST(Campaign, BadFilesNameFileLineAndField) {
  ExpectInputError(CampaignText(10) + "trails: 5\n", 14, "trails");
  ExpectInputError("mission: mission.yaml\nguidance: {mode: open-loop, bank_deg: 40}\nseed: 1\n", 1,
                   "trials");
  ExpectInputError(
      "mission: mission.yaml\nguidance: {mode: open-loop, bank_deg: 400}\n"
      "trials: 3\nseed: 1\n",
      2, "guidance.bank_deg");
  ExpectInputError(
      "mission: mission.yaml\nguidance: {mode: closed, bank_deg: 4}\n"
      "trials: 3\nseed: 1\n",
      2, "guidance.mode");
  ExpectInputError(
      "mission: nowhere.yaml\nguidance: {mode: open-loop, bank_deg: 4}\n"
      "trials: 3\nseed: 1\n",
      1, "mission");
  ExpectInputError(CampaignText(10, "sometimes"), 13, "retention");
  ExpectInputError(CampaignText(10, "{worst: 3, metric: colour}"), 13, "retention.metric");
  ExpectInputError(CampaignText(10, "{every: 0}"), 13, "retention.every");
  ExpectInputError(CampaignText(0), 3, "trials");
  ExpectInputError(CampaignText(10, "all", "pseudo_random", -4), 4, "seed");
}

TEST(Campaign, MissionQuantitiesAreSampledAndApplied) {
  ScratchDir dir("quantities");
  std::string text = CampaignText(10);
  text.replace(text.find("retention"), 0,
               "  vehicle.mass_kg: {distribution: uniform, min: -10, max: 10, unit: percent}\n"
               "  heat_rate_coefficient: {distribution: normal, sd: 1e-6}\n"
               "  entry.speed_m_s: {distribution: uniform, min: -5, max: 5}\n"
               "  plant.actuator_time_constant_s: 0.7\n");
  const CampaignConfig c = LoadCampaign(WriteCampaign(dir, "c.yaml", text));
  const std::vector<std::string> names = c.dispersions.InputNames();
  for (const char* n : {"vehicle.mass_kg", "heat_rate_coefficient", "entry.speed_m_s",
                        "plant.actuator_time_constant_s"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
  }
  for (std::uint64_t k = 0; k < 10; ++k) {
    const dispersions::TrialInputs in = c.dispersions.Sample(c.seed, k, 10);
    // Reproducible from (seed, index) alone.
    EXPECT_EQ(in.values, c.dispersions.Sample(c.seed, k, 10).values);
    const double mass = in.values.at("vehicle.mass_kg");
    EXPECT_GE(mass, 0.9 * 104305.0);
    EXPECT_LE(mass, 1.1 * 104305.0);
    const guidance::TrialSetup s = MakeTrialSetup(c, in);
    // Mass enters as Aref/m: CL and CD multipliers times m0/m.
    EXPECT_NEAR(s.environment.lift_multiplier, in.values.at("cl") * 104305.0 / mass, 1e-14);
    EXPECT_NEAR(s.environment.drag_multiplier, in.values.at("cd") * 104305.0 / mass, 1e-14);
    EXPECT_NEAR(s.environment.heat_rate_multiplier, in.values.at("heat_rate_coefficient") / 1.65e-4,
                1e-14);
    EXPECT_NEAR(s.environment.actuator_time_constant_multiplier, (0.5 + 0.7) / 0.5, 1e-14);
    EXPECT_EQ(in.values.at("plant.actuator_time_constant_s"), 0.5 + 0.7);
    // Both the path and the Table 6.1 speed delta move the entry speed.
    EXPECT_NEAR(s.initial_state.speed_m_s,
                in.values.at("entry.speed_m_s") + in.values.at("initial_speed_m_s"), 1e-9);
  }
  EXPECT_NE(c.dispersions.Sample(c.seed, 0, 10).values.at("vehicle.mass_kg"),
            c.dispersions.Sample(c.seed, 1, 10).values.at("vehicle.mass_kg"));
}

TEST(Campaign, BadMissionQuantityNamesFileLineAndField) {
  const auto with = [](const std::string& line) {
    std::string text = CampaignText(10);
    text.replace(text.find("retention"), 0, line);
    return text;
  };
  // Line 13: after the 12 lines of CampaignText up to cd.
  ExpectInputError(with("  vehicle.mas_kg: {distribution: uniform, min: -1, max: 1}\n"), 13,
                   "dispersions.vehicle.mas_kg");
  ExpectInputError(with("  planet.radius_m: {distribution: uniform, min: -1, max: 1}\n"), 13,
                   "dispersions.planet.radius_m");
  ExpectInputError(with("  atmosphere.model: {distribution: uniform, min: -1, max: 1}\n"), 13,
                   "dispersions.atmosphere.model");
  // A positive quantity whose distribution reaches zero.
  ExpectInputError(with("  vehicle.mass_kg: {distribution: uniform, min: -200, max: 1, unit: "
                        "percent}\n"),
                   13, "dispersions.vehicle.mass_kg");
  // Table scales exist only for table vehicles.
  ExpectInputError(with("  vehicle.lift_coefficient.scale: {distribution: uniform, min: -0.1, "
                        "max: 0.1}\n"),
                   13, "dispersions.vehicle.lift_coefficient.scale");
}

TEST(Campaign, ClosedLoopGuidanceSettingsAreValidated) {
  ScratchDir dir("mode");
  std::string text = CampaignText(10);
  text.replace(text.find("{mode: open-loop, bank_deg: 40}"), 31, "{mode: offline, cycles: 0}");
  // The guidance block is parsed into typed settings with the campaign file,
  // before any reference is optimized.
  try {
    LoadCampaign(WriteCampaign(dir, "c.yaml", text));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(e.field().find("cycles"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("c.yaml"), std::string::npos) << e.what();
  }
}

TEST(Campaign, MissionChangeIsParsed) {
  ScratchDir dir("change");
  const std::string text = CampaignText(10) +
                           "mission_change:\n  name: divert\n  time_s: 300\n"
                           "  target: {latitude_deg: 65, longitude_deg: 14}\n";
  const CampaignConfig c = LoadCampaign(WriteCampaign(dir, "c.yaml", text));
  ASSERT_TRUE(c.mission_change.has_value());
  EXPECT_EQ(c.mission_change->name, "divert");
  EXPECT_EQ(c.mission_change->time_s, 300.0);
  EXPECT_EQ(c.mission_change->target.latitude_deg, 65.0);
  EXPECT_EQ(c.mission_change->target.altitude_m, c.mission.target.altitude_m);
}

TEST(Retention, PoliciesSelectTheRightTrials) {
  RetentionPolicy p;
  p.mode = RetentionPolicy::Mode::kEvery;
  p.every = 5;
  EXPECT_TRUE(p.MayRetain(10, guidance::TrialStatus::kOk));
  EXPECT_FALSE(p.MayRetain(11, guidance::TrialStatus::kOk));
  p.mode = RetentionPolicy::Mode::kFailures;
  EXPECT_FALSE(p.MayRetain(10, guidance::TrialStatus::kOk));
  EXPECT_TRUE(p.MayRetain(10, guidance::TrialStatus::kIntegratorFailure));
  EXPECT_TRUE(LargerIsWorse("miss_distance_m"));
  EXPECT_FALSE(LargerIsWorse("margin_heat_rate"));
}

}  // namespace
}  // namespace corridor::montecarlo
