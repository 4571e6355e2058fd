// Tests of core/guidance/trial_loop.cc, the one trial loop (Guidance::Fly),
// with a scripted law whose every answer the test chooses: the cycles it is
// called at, what it is told (the true state plus the navigation error, the
// target in force), the flight against the plant flown alone under the same
// command, and the outcomes the loop records for a law that fails, throws or
// falls back in every cycle.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/guidance/guidance.h"

namespace corridor::guidance {
namespace {

const std::string kMission = std::string(CORRIDOR_SOURCE_DIR) + "/configs/missions/rlv-entry.yaml";

// What the scripted law does in each cycle.
struct Script {
  double bank_deg = 20.0;
  int fail_at_cycle = -1;                   // throw LawFailure in this cycle
  int throw_at_cycle = -1;                  // throw std::runtime_error in this cycle
  bool fall_back = false;                   // flag every cycle's record as a fallback
  std::vector<CycleInput>* seen = nullptr;  // the inputs, as the loop gave them
};

class ScriptedTrial final : public TrialLaw {
 public:
  explicit ScriptedTrial(const Script& s) : s_(s) {}
  CycleOutput Cycle(const CycleInput& in) override {
    if (s_.seen) s_.seen->push_back(in);
    if (in.cycle == s_.fail_at_cycle) throw LawFailure("scripted failure");
    if (in.cycle == s_.throw_at_cycle) throw std::runtime_error("scripted exception");
    CycleOutput out;
    out.command = plant::BankCommand::Constant(s_.bank_deg);
    CycleRecord rec;
    rec.cycle = in.cycle;
    rec.time_s = in.time_s;
    rec.fallback = s_.fall_back;
    out.record = rec;
    out.solver.calls = 1;
    return out;
  }

 private:
  Script s_;
};

class ScriptedGuidance final : public Guidance {
 public:
  ScriptedGuidance(const mission::Mission& m, int cycles, Script s)
      : Guidance(m, std::make_shared<const models::EntryModel>(m.model)),
        cycles_(cycles),
        script_(s) {}
  std::string Name() const override { return "scripted"; }
  CycleSchedule Schedule(const TrialSetup&) const override {
    return {cycles_, mission().flight_time_s};
  }
  std::unique_ptr<TrialLaw> Start(const TrialSetup&) const override {
    return std::make_unique<ScriptedTrial>(script_);
  }

 private:
  int cycles_;
  Script script_;
};

class TrialLoop : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { mission_ = new mission::Mission(mission::LoadMission(kMission)); }
  static void TearDownTestSuite() {
    delete mission_;
    mission_ = nullptr;
  }
  static TrialSetup Nominal() {
    TrialSetup s;
    s.initial_state = mission_->entry;
    return s;
  }
  static mission::Mission* mission_;
};
mission::Mission* TrialLoop::mission_ = nullptr;

// Four cycles of a constant 20 deg command fly as the plant alone flies that
// command over the whole flight (the loop only restarts the command at each
// cycle, so the two agree to the integrator's tolerance), and the law is
// called at t0 + k (tf - t0) / 4 with the true state.
TEST_F(TrialLoop, ConstantCommandCyclesFlyAsThePlantAlone) {
  std::vector<CycleInput> seen;
  Script script;
  script.seen = &seen;
  const ScriptedGuidance g(*mission_, 4, script);
  const TrialOutcome o = g.Fly(Nominal());
  ASSERT_EQ(o.status, TrialStatus::kOk) << o.failure_reason;
  ASSERT_EQ(seen.size(), 4u);
  const double t0 = mission_->entry.time_s, tf = mission_->flight_time_s;
  for (int k = 0; k < 4; ++k) {
    const CycleInput& in = seen[static_cast<std::size_t>(k)];
    EXPECT_EQ(in.cycle, k);
    EXPECT_EQ(in.cycles, 4);
    EXPECT_DOUBLE_EQ(in.time_s, t0 + k * (tf - t0) / 4);
    EXPECT_DOUBLE_EQ(in.end_time_s, t0 + (k + 1) * (tf - t0) / 4);
    EXPECT_DOUBLE_EQ(in.final_time_s, tf);
    EXPECT_EQ(in.target.latitude_deg, mission_->target.latitude_deg);
  }
  EXPECT_EQ(seen[0].navigated.altitude_m, mission_->entry.altitude_m);
  EXPECT_EQ(o.cycles.size(), 4u);
  EXPECT_EQ(o.solver_calls, 4);

  const models::EntryModel model(mission_->model);
  const plant::FlightSummary alone = plant::Fly(model, {}, mission_->plant, mission_->entry,
                                                plant::BankCommand::Constant(20.0), tf);
  const plant::FlightState a = alone.final_state;
  const plant::FlightState b = o.trajectory.StateAt(o.trajectory.size() - 1);
  EXPECT_DOUBLE_EQ(b.time_s, tf);
  EXPECT_NEAR(b.altitude_m, a.altitude_m, 1.0);
  EXPECT_NEAR(b.speed_m_s, a.speed_m_s, 0.01);
  EXPECT_NEAR(b.latitude_deg, a.latitude_deg, 1e-5);
  EXPECT_NEAR(o.report.flight.heat_rate_W_m2.value, alone.heat_rate_W_m2.value,
              1e-3 * alone.heat_rate_W_m2.value);
}

// The law is told the true state plus the cycle's navigation error; the plant
// flies the true state, so the flight is the same.
TEST_F(TrialLoop, TheLawSeesTheNavigationErrorThePlantDoesNot) {
  std::vector<CycleInput> seen;
  Script script;
  script.seen = &seen;
  const ScriptedGuidance g(*mission_, 2, script);
  const TrialOutcome exact = g.Fly(Nominal());
  seen.clear();
  TrialSetup noisy = Nominal();
  noisy.navigation_error = [](int k) { return StateError{100.0 * (k + 1), 0, 0, 5.0, 0, 0}; };
  const TrialOutcome o = g.Fly(noisy);
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_DOUBLE_EQ(seen[0].navigated.altitude_m, mission_->entry.altitude_m + 100.0);
  EXPECT_DOUBLE_EQ(seen[0].navigated.speed_m_s, mission_->entry.speed_m_s + 5.0);
  EXPECT_DOUBLE_EQ(o.report.miss_distance_m, exact.report.miss_distance_m);
}

// A law failure in cycle 2 of 4 ends the flight at that cycle's start, as a
// guidance failure with the law's message and the cycle named; any other
// exception is recorded as one, with its message.
TEST_F(TrialLoop, ALawFailureAndAnExceptionAreRecordedOutcomes) {
  Script fails;
  fails.fail_at_cycle = 2;
  const TrialOutcome f = ScriptedGuidance(*mission_, 4, fails).Fly(Nominal());
  EXPECT_EQ(f.status, TrialStatus::kGuidanceFailure);
  EXPECT_NE(f.failure_reason.find("scripted failure"), std::string::npos) << f.failure_reason;
  EXPECT_NE(f.failure_reason.find("cycle 2"), std::string::npos) << f.failure_reason;
  EXPECT_EQ(f.cycles.size(), 2u);
  EXPECT_NEAR(f.trajectory.StateAt(f.trajectory.size() - 1).time_s,
              mission_->entry.time_s + 0.5 * (mission_->flight_time_s - mission_->entry.time_s),
              1e-6);
  Script throws;
  throws.throw_at_cycle = 1;
  const TrialOutcome e = ScriptedGuidance(*mission_, 4, throws).Fly(Nominal());
  EXPECT_EQ(e.status, TrialStatus::kException);
  EXPECT_EQ(e.failure_reason, "scripted exception");
}

// A flight whose every cycle fell back was never guided: a guidance failure,
// although it flew to the end.
TEST_F(TrialLoop, EveryCycleFallingBackIsNotOk) {
  Script script;
  script.fall_back = true;
  const TrialOutcome o = ScriptedGuidance(*mission_, 3, script).Fly(Nominal());
  EXPECT_EQ(o.status, TrialStatus::kGuidanceFailure);
  EXPECT_NE(o.failure_reason.find("every one of the 3"), std::string::npos) << o.failure_reason;
  EXPECT_DOUBLE_EQ(o.trajectory.StateAt(o.trajectory.size() - 1).time_s, mission_->flight_time_s);
}

}  // namespace
}  // namespace corridor::guidance
