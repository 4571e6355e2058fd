// Tests of core/guidance/plugin_law.cc: loading guidance plug-ins, the
// errors of broken ones, trial failures reported by a plug-in, and the host
// services against independent computations.
#include "core/guidance/plugin_law.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/common/error.h"
#include "core/guidance/open_loop.h"
#include "core/guidance/registry.h"

namespace corridor::guidance {
namespace {

const std::string kMission = std::string(CORRIDOR_SOURCE_DIR) + "/configs/missions/rlv-entry.yaml";

// The test plug-ins, built into build/plugins/ (tests/CMakeLists.txt).
std::string Plugin(const std::string& name) {
  return (std::filesystem::path(CORRIDOR_BINARY).parent_path() / "plugins" /
          ("libcorridor_test_plugin" + name + ".so"))
      .string();
}
const std::string kPlugin = Plugin("");
const std::string kWrongVersion = Plugin("_wrong_version");
const std::string kMissingSymbol = Plugin("_missing_symbol");

class PluginLawTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { mission_ = new mission::Mission(mission::LoadMission(kMission)); }
  static void TearDownTestSuite() {
    delete mission_;
    mission_ = nullptr;
  }

  // Parses `block` (YAML, the mapping under a campaign's `guidance:`) as the
  // guidance block of a file in `dir`.
  static GuidanceSpec Parse(const std::string& block, const std::string& dir = "/") {
    std::string text = "guidance:\n";
    std::size_t start = 0;
    while (start < block.size()) {
      const std::size_t end = block.find('\n', start);
      text += "  " + block.substr(start, end - start) + "\n";
      if (end == std::string::npos) break;
      start = end + 1;
    }
    // A plug-in's settings do not depend on the mission's optimizer settings.
    const scp::ScpSettings optimizer;
    return ParseGuidance(ConfigNode::LoadString(text, "campaign.yaml").Child("guidance"),
                         {*mission_, optimizer, dir});
  }
  static std::string Block(const std::string& library, const std::string& extra = "") {
    return "mode: plugin\nlibrary: " + library + "\ncycles: 4\n" + extra;
  }
  static TrialSetup Nominal() {
    TrialSetup s;
    s.initial_state = mission_->entry;
    return s;
  }
  static void ExpectInputError(const std::string& block, const std::string& field,
                               const std::string& text) {
    try {
      const GuidanceSpec spec = Parse(block);
      MakeGuidance(spec, *mission_);
      FAIL() << "no error for " << block;
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), field) << e.what();
      EXPECT_EQ(e.source(), "campaign.yaml") << e.what();
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    }
  }

  static mission::Mission* mission_;
};
mission::Mission* PluginLawTest::mission_ = nullptr;

TEST_F(PluginLawTest, BrokenLibrariesAreInputErrorsBeforeAnyTrial) {
  ExpectInputError(Block("/no/such/libfoo.so"), "guidance.library", "does not exist");
  // A file that is not a shared library.
  ExpectInputError(Block(kMission), "guidance.library", "could not be loaded");
  ExpectInputError(Block(kMissingSymbol), "guidance.library", "corridor_guidance_cycle");
  ExpectInputError(Block(kWrongVersion), "guidance.library", "interface version 1");
  // Settings the plug-in refuses, and keys the block does not have.
  ExpectInputError(Block(kPlugin, "settings: {refuse: true}\n"), "guidance.settings",
                   "settings refused");
  ExpectInputError(Block(kPlugin, "setings: {}\n"), "guidance.setings", "unknown key");
  ExpectInputError(Block(kPlugin, "settings: [1, 2]\n"), "guidance.settings", "mapping");
  ExpectInputError("mode: plugin\ncycles: 4\n", "guidance.library", "");
}

TEST_F(PluginLawTest, RelativeLibraryPathsResolveAgainstTheFileNamingThem) {
  const std::filesystem::path lib(kPlugin);
  const GuidanceSpec spec = Parse(Block(lib.filename().string()), lib.parent_path().string());
  EXPECT_EQ(SettingsAs<PluginSettings>(*spec.settings).library_path,
            std::filesystem::absolute(lib).lexically_normal().string());
  EXPECT_THROW(Parse(Block(lib.filename().string()), "/"), InputError);
}

// A plug-in commanding a constant bank flies the open-loop constant-bank
// flight: the same plant, only restarted at each cycle boundary.
TEST_F(PluginLawTest, AConstantBankPluginFliesLikeOpenLoop) {
  const auto g = MakeGuidance(Parse(Block(kPlugin, "settings: {bank_deg: 35}\n")), *mission_);
  EXPECT_EQ(g->Name(), "plugin");
  const TrialOutcome p = g->Fly(Nominal());
  const OpenLoopGuidance open(*mission_,
                              std::make_shared<const models::EntryModel>(mission_->model),
                              plant::BankCommand::Constant(35.0));
  const TrialOutcome o = open.Fly(Nominal());
  ASSERT_EQ(p.status, TrialStatus::kOk) << p.failure_reason;
  ASSERT_EQ(p.cycles.size(), 4u);
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(p.cycles[static_cast<std::size_t>(k)].cycle, k);
    EXPECT_EQ(p.cycles[static_cast<std::size_t>(k)].tracking_iterations, k);  // the law's own count
    EXPECT_EQ(p.cycles[static_cast<std::size_t>(k)].tracking_status, "ok");
    EXPECT_NEAR(p.cycles[static_cast<std::size_t>(k)].time_s, 400.0 * k, 1e-9);
  }
  EXPECT_EQ(p.solver_calls, 4);
  const plant::FlightState& a = p.report.flight.final_state;
  const plant::FlightState& b = o.report.flight.final_state;
  EXPECT_EQ(p.report.flight.termination, o.report.flight.termination);
  EXPECT_NEAR(a.time_s, b.time_s, 1e-6);
  EXPECT_NEAR(a.altitude_m, b.altitude_m, 1.0);
  EXPECT_NEAR(a.longitude_deg, b.longitude_deg, 1e-5);
  EXPECT_NEAR(a.latitude_deg, b.latitude_deg, 1e-5);
  EXPECT_NEAR(p.report.margin_heat_rate, o.report.margin_heat_rate, 1e-6);
}

TEST_F(PluginLawTest, ALawThatFailsEndsItsTrialAsAGuidanceFailure) {
  const auto g = MakeGuidance(Parse(Block(kPlugin, "settings: {bank_deg: 35, fail_at_cycle: 2}\n")),
                              *mission_);
  const TrialOutcome o = g->Fly(Nominal());
  EXPECT_EQ(o.status, TrialStatus::kGuidanceFailure);
  EXPECT_NE(o.failure_reason.find("failing on purpose at cycle 2"), std::string::npos)
      << o.failure_reason;
  EXPECT_NE(o.failure_reason.find("guidance cycle 2"), std::string::npos) << o.failure_reason;
  // The two good cycles were flown and recorded; the flight stops at the third.
  EXPECT_EQ(o.cycles.size(), 2u);
  EXPECT_NEAR(o.report.flight.final_state.time_s, 800.0, 1e-6);

  // A command the host cannot fly is the law's failure too.
  const auto bad =
      MakeGuidance(Parse(Block(kPlugin, "settings: {bad_command: true}\n")), *mission_);
  const TrialOutcome b = bad->Fly(Nominal());
  EXPECT_EQ(b.status, TrialStatus::kGuidanceFailure);
  EXPECT_NE(b.failure_reason.find("do not increase"), std::string::npos) << b.failure_reason;
}

TEST_F(PluginLawTest, SettingsReachThePluginAsJson) {
  const YAML::Node n =
      YAML::Load("{a: 1.5, b: [1, -2e3, x], c: {d: true, e: null}, f: '12', g: \"q\\\"uote\"}");
  EXPECT_EQ(YamlToJson(n),
            "{\"a\":1.5,\"b\":[1.0,-2000.0,\"x\"],\"c\":{\"d\":true,\"e\":null},\"f\":\"12\","
            "\"g\":\"q\\\"uote\"}");
}

// The host services against the model's own functions and a finite
// difference of the host's propagation.
TEST_F(PluginLawTest, HostServicesAgreeWithTheModel) {
  const models::EntryModel model(mission_->model);
  const corridor_mission_info info = MissionInfo(*mission_);
  EXPECT_DOUBLE_EQ(info.planet_radius_m, 6378000.0);
  EXPECT_DOUBLE_EQ(info.flight_time_s, 1600.0);
  EXPECT_DOUBLE_EQ(info.target.latitude_deg, 70.0);
  EXPECT_EQ(info.terminal_quantity, CORRIDOR_TERMINAL_NONE);
  const PluginHost host(*mission_, model, info);
  const corridor_host& h = host.host();
  corridor_state s{100.0, 60000.0, 3.0, 10.0, 7000.0, -1.0, 30.0, 20.0};
  char message[256] = {};
  corridor_aero a{};
  ASSERT_EQ(h.aero(h.context, &s, &a, message, sizeof message), 0) << message;
  // Drag and lift from their definitions: q S C / m with CD and CL at the
  // schedule's angle of attack, recovered here from the ratio and the
  // heat-rate law kQ sqrt(rho) V^3.15.
  const double rho = mission_->model.atmosphere->Density(60000.0);
  EXPECT_DOUBLE_EQ(a.density_kg_m3, rho);
  EXPECT_NEAR(a.heat_rate_W_m2, 1.65e-4 * std::sqrt(rho) * std::pow(7000.0, 3.15),
              1e-9 * a.heat_rate_W_m2);
  EXPECT_NEAR(a.dynamic_pressure_Pa, 0.5 * rho * 7000.0 * 7000.0, 1e-9 * a.dynamic_pressure_Pa);
  EXPECT_NEAR(a.normal_load_g, std::hypot(a.lift_m_s2, a.drag_m_s2) / 9.81, 1e-9);
  EXPECT_GT(a.drag_m_s2, 0.0);

  // d/dt against (propagate(t + dt) - propagate(t - dt)) / (2 dt) at a bank
  // the actuator already holds.
  double d[6];
  ASSERT_EQ(h.derivatives(h.context, &s, s.bank_deg, d, message, sizeof message), 0) << message;
  // Richardson: (4 (x(dt) - x0) - (x(2 dt) - x0)) / (2 dt), second order.
  const double dt = 0.05;
  const double times[1] = {0.0};
  const double banks[1] = {s.bank_deg};
  corridor_state one{}, two{};
  ASSERT_EQ(
      h.propagate(h.context, &s, times, banks, 1, s.time_s + dt, &one, message, sizeof message), 0)
      << message;
  ASSERT_EQ(
      h.propagate(h.context, &s, times, banks, 1, s.time_s + 2 * dt, &two, message, sizeof message),
      0)
      << message;
  EXPECT_NEAR(one.time_s, s.time_s + dt, 1e-9);
  auto rate = [&](double x0, double x1, double x2) {
    return (4.0 * (x1 - x0) - (x2 - x0)) / (2.0 * dt);
  };
  const double fd[6] = {rate(s.altitude_m, one.altitude_m, two.altitude_m),
                        rate(s.longitude_deg, one.longitude_deg, two.longitude_deg),
                        rate(s.latitude_deg, one.latitude_deg, two.latitude_deg),
                        rate(s.speed_m_s, one.speed_m_s, two.speed_m_s),
                        rate(s.flight_path_deg, one.flight_path_deg, two.flight_path_deg),
                        rate(s.heading_deg, one.heading_deg, two.heading_deg)};
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(d[i], fd[i], 1e-5 * std::abs(d[i]) + 1e-9) << i;
  corridor_state ahead{};
  // Errors come back as codes with messages, never exceptions.
  corridor_state bad = s;
  bad.speed_m_s = std::nan("");
  EXPECT_NE(h.derivatives(h.context, &bad, 0.0, d, message, sizeof message), 0);
  EXPECT_NE(std::string(message).find("non-finite"), std::string::npos) << message;
  EXPECT_NE(
      h.propagate(h.context, &s, times, banks, 0, s.time_s + 1.0, &ahead, message, sizeof message),
      0);
}

}  // namespace
}  // namespace corridor::guidance
