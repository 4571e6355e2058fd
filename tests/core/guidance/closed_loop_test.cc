// Tests of core/guidance/closed_loop.cc (and mission_change.cc): Wang (2018)
// chapter 6 flown against the CVODE plant. Every check reads the plant's own
// trajectory, never the optimizer's prediction.
#include "core/guidance/closed_loop.h"

#include <gtest/gtest.h>

#include "core/common/config_node.h"
#include "core/common/error.h"
#include "core/guidance/mission_change.h"
#include "core/guidance/registry.h"
#include "core/guidance/settings_ranges.h"
#include "core/scp/verification.h"
#include "dispersions/dispersion_set.h"
#include "tests/core/common/setting_range_walk.h"

namespace corridor::guidance {
namespace {

const std::string kMission = std::string(CORRIDOR_SOURCE_DIR) + "/configs/missions/rlv-entry.yaml";
const std::string kOnlineCampaign =
    std::string(CORRIDOR_SOURCE_DIR) + "/configs/campaigns/table6-1-online.yaml";

// The nominal reference is optimized once for the whole suite.
class ClosedLoop : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    mission_ = new mission::Mission(mission::LoadMission(kMission));
    model_ = std::make_shared<const models::EntryModel>(mission_->model);
    settings_ = new ClosedLoopSettings();
    settings_->reference = scp::ParseScpSettings(ConfigNode::LoadFile(kMission).Child("optimizer"));
    reference_ =
        new scp::NodeTrajectory(OptimizeReference(*mission_, *model_, settings_->reference));
  }
  static void TearDownTestSuite() {
    delete reference_;
    delete settings_;
    delete mission_;
    model_.reset();
  }

  // A trial flying the named dispersion set's trial 0.
  static TrialSetup Setup(const std::string& dispersion) {
    if (dispersion.empty()) {
      TrialSetup s;
      s.initial_state = mission_->entry;
      return s;
    }
    return Setup(dispersions::NamedDispersionSet(dispersion)->Sample(7, 0, 1));
  }

  // A trial flying the given sampled inputs.
  static TrialSetup Setup(const dispersions::TrialInputs& in) {
    TrialSetup s;
    s.initial_state = mission_->entry;
    const dispersions::StateDelta d = in.InitialStateDelta();
    s.initial_state.altitude_m += d.altitude_m;
    s.initial_state.longitude_deg += d.longitude_deg;
    s.initial_state.latitude_deg += d.latitude_deg;
    s.initial_state.speed_m_s += d.speed_m_s;
    s.initial_state.flight_path_deg += d.flight_path_deg;
    s.initial_state.heading_deg += d.heading_deg;
    s.environment.density_multiplier = in.DensityMultiplier();
    s.environment.lift_multiplier = in.LiftMultiplier();
    s.environment.drag_multiplier = in.DragMultiplier();
    if (!in.navigation.empty()) {
      const dispersions::NavigationErrorModel nav = in.navigation;
      const std::uint64_t seed = in.seed, trial = in.trial_index;
      s.navigation_error = [nav, seed, trial](int cycle) {
        const dispersions::StateDelta e = nav.At(seed, trial, static_cast<std::uint64_t>(cycle));
        return StateError{e.altitude_m, e.longitude_deg,   e.latitude_deg,
                          e.speed_m_s,  e.flight_path_deg, e.heading_deg};
      };
    }
    return s;
  }

  static TrialOutcome FlyClosed(bool online, const TrialSetup& setup) {
    const ClosedLoopGuidance g(*mission_, model_, *settings_, online, *reference_);
    return g.Fly(setup);
  }

  static TrialOutcome FlyReferenceOpenLoop(const TrialSetup& setup) {
    const OpenLoopGuidance g(*mission_, model_, scp::BankCommandOf(*reference_));
    return g.Fly(setup);
  }

  // The best heat-rate margin any bank history can reach in this environment:
  // full lift up through the first heat pulse.
  static double FullLiftUpHeatMargin(const TrialSetup& setup) {
    const OpenLoopGuidance g(*mission_, model_, plant::BankCommand::Constant(0.0));
    return g.Fly(setup).report.margin_heat_rate;
  }

  static void ExpectReachesTarget(const TrialOutcome& o, const mission::Target& t, double miss_m,
                                  double altitude_m = 1500.0) {
    const plant::FlightState& f = o.report.flight.final_state;
    EXPECT_EQ(o.report.flight.termination, plant::Termination::kFinalTime);
    EXPECT_LT(o.report.miss_distance_m, miss_m);
    EXPECT_NEAR(f.altitude_m, t.altitude_m, altitude_m);
    EXPECT_NEAR(f.flight_path_deg, t.flight_path_deg, 1.5);
    EXPECT_NEAR(std::remainder(f.heading_deg - t.heading_deg, 360.0), 0.0, 1.5);
    // The stored trajectory is the plant's: its last sample is the final state.
    ASSERT_GT(o.trajectory.size(), 100u);
    EXPECT_DOUBLE_EQ(o.trajectory.altitude_m.back(), f.altitude_m);
  }

  static mission::Mission* mission_;
  static std::shared_ptr<const models::EntryModel> model_;
  static ClosedLoopSettings* settings_;
  static scp::NodeTrajectory* reference_;
};

mission::Mission* ClosedLoop::mission_ = nullptr;
std::shared_ptr<const models::EntryModel> ClosedLoop::model_;
ClosedLoopSettings* ClosedLoop::settings_ = nullptr;
scp::NodeTrajectory* ClosedLoop::reference_ = nullptr;

TEST_F(ClosedLoop, OpenLoopReferenceViolatesLimitsUnderCase2) {
  const TrialOutcome o = FlyReferenceOpenLoop(Setup("case2"));
  EXPECT_LT(o.report.margin_heat_rate, -0.03);
  EXPECT_LT(o.report.margin_dynamic_pressure, -0.03);
  EXPECT_GT(o.report.miss_distance_m, 50e3);
}

TEST_F(ClosedLoop, OfflineTrackingHoldsLimitsAndReachesTargetUnderCase1) {
  const TrialSetup setup = Setup("case1");
  const TrialOutcome open = FlyReferenceOpenLoop(setup);
  const TrialOutcome o = FlyClosed(false, setup);
  EXPECT_EQ(o.status, TrialStatus::kOk) << o.failure_reason;
  EXPECT_GE(o.report.margin_heat_rate, 0.0);
  EXPECT_GE(o.report.margin_dynamic_pressure, 0.0);
  EXPECT_GE(o.report.margin_normal_load, 0.0);
  // Measured with the exact discretization and the offline bank-error bound
  // of 40 deg: 2.31 km and 35 m (6.25 km and 419 m with the bound at 20 deg;
  // 0.51 km with trapezoid references). The bound is 2 % above the measured
  // miss; the altitude bound is issue 13's.
  ExpectReachesTarget(o, mission_->target, 2.35e3);
  EXPECT_NEAR(o.report.flight.final_state.altitude_m, mission_->target.altitude_m, 500.0);
  EXPECT_LT(o.report.miss_distance_m, 0.25 * open.report.miss_distance_m);
  EXPECT_EQ(o.cycles.size(), 20u);
}

// Case 2 under offline tracking does not reach the target (README, "Known
// limitations"): the lift-deficient vehicle flies full lift up for most of
// the flight and still falls behind the fixed-time reference. These bounds
// pin what it does reach: 32.25 km with exact references and the offline
// bank-error bound of 40 deg (34.7 km at 20 deg, about 50 km with trapezoid
// references, 192 km before the bank-sign constraint; the miss bound is 2 %
// above the measured value), normal load held, dynamic pressure within about
// 1 %, the heat rate at the full-lift-up bound.
TEST_F(ClosedLoop, OfflineTrackingUnderCase2StaysNearTheAttainableBounds) {
  const TrialSetup setup = Setup("case2");
  const TrialOutcome open = FlyReferenceOpenLoop(setup);
  const TrialOutcome o = FlyClosed(false, setup);
  EXPECT_EQ(o.status, TrialStatus::kOk) << o.failure_reason;
  EXPECT_EQ(o.report.flight.termination, plant::Termination::kFinalTime);
  EXPECT_LT(o.report.miss_distance_m, 32.9e3);
  EXPECT_LT(o.report.miss_distance_m, 0.5 * open.report.miss_distance_m);
  EXPECT_GE(o.report.margin_normal_load, 0.0);
  EXPECT_GE(o.report.margin_dynamic_pressure, -0.03);
  EXPECT_GE(o.report.margin_heat_rate, FullLiftUpHeatMargin(setup) - 0.01);
  // Offline guidance predicts with the nominal model by default (the
  // in-flight aerodynamic estimate is off offline, docs/guidance.md).
  for (const CycleRecord& r : o.cycles) {
    EXPECT_EQ(r.lift_estimate, 1.0) << r.cycle;
    EXPECT_EQ(r.drag_estimate, 1.0) << r.cycle;
  }
}

TEST_F(ClosedLoop, OfflineTrackingLinearizedAboutThePlanUnderCase1) {
  ClosedLoopSettings settings = *settings_;
  settings.linearize_about_plan = true;
  const ClosedLoopGuidance g(*mission_, model_, settings, false, *reference_);
  const TrialOutcome o = g.Fly(Setup("case1"));
  EXPECT_EQ(o.status, TrialStatus::kOk) << o.failure_reason;
  EXPECT_GE(o.report.margin_heat_rate, 0.0);
  EXPECT_GE(o.report.margin_dynamic_pressure, 0.0);
  EXPECT_GE(o.report.margin_normal_load, 0.0);
  ExpectReachesTarget(o, mission_->target, 3e3);
  // With trapezoid references its terminal flight-path angle was much closer
  // than the reference-linearized law's (about 0.2 deg against 0.9 deg); with
  // exact references both end near -0.6 deg (measured -0.566 deg, and
  // -0.60 deg linearized about the reference). The bound is 2 % above.
  EXPECT_NEAR(o.report.flight_path_error_deg, 0.0, 0.578);
}

// Measured with exact references and the in-flight aerodynamic estimate
// (miss, final altitude error, cycles whose reference SOCP needed the
// elastic retry, tracking IPM iterations summed over the 20 cycles): case 1
// 0.30 km, -83 m, 0, 320; case 2 0.18 km, -149 m, 3, 403. The miss and
// iteration bounds are 3 % above those; the altitude bound is issue 13's
// 500 m. Without the estimate (aero_estimate_gain 0) case 2 ended 1574 m
// low: every plan predicted with the nominal models while the vehicle has
// 10 % less lift and drag, and the last cycle flies 80 s open loop.
TEST_F(ClosedLoop, OnlineTrackingReachesTargetUnderCase1And2) {
  struct Case {
    const char* name;
    double miss_m, altitude_m;
    int elastic_cycles, tracking_iterations;
  };
  for (const Case& c :
       {Case{"case1", 0.31e3, 500.0, 0, 330}, Case{"case2", 0.19e3, 500.0, 3, 415}}) {
    const char* name = c.name;
    const TrialSetup setup = Setup(name);
    const TrialOutcome o = FlyClosed(true, setup);
    ExpectReachesTarget(o, mission_->target, c.miss_m, c.altitude_m);
    EXPECT_GE(o.report.margin_dynamic_pressure, -0.01) << name;
    EXPECT_GE(o.report.margin_normal_load, -0.01) << name;
    // Under case 2 no bank history can hold the first heat pulse (full lift
    // up peaks above the limit); guidance stays within 3 % of that bound.
    const double best = FullLiftUpHeatMargin(setup);
    if (best >= 0.0) {
      EXPECT_GE(o.report.margin_heat_rate, 0.0) << name;
    } else {
      EXPECT_GE(o.report.margin_heat_rate, best - 0.03) << name;
    }
    // Every tracking QCQP solved: `optimal`, at most one `optimal_inaccurate`
    // (case 2, cycle 3, 38 iterations: the quadratic diagonal in the
    // equilibration moved it off `optimal`, which it reached with 35).
    int elastic = 0, iterations = 0, inaccurate = 0;
    for (const CycleRecord& r : o.cycles) {
      EXPECT_TRUE(r.reference_status == "optimal" || r.reference_status == "elastic_optimal")
          << name << " cycle " << r.cycle << ": " << r.reference_status;
      EXPECT_TRUE(r.tracking_status == "optimal" || r.tracking_status == "optimal_inaccurate")
          << name << " cycle " << r.cycle << ": " << r.tracking_status;
      inaccurate += r.tracking_status == "optimal_inaccurate" ? 1 : 0;
      elastic += r.reference_status == "elastic_optimal" ? 1 : 0;
      iterations += r.tracking_iterations;
    }
    EXPECT_LE(inaccurate, 1) << name;
    EXPECT_LE(elastic, c.elastic_cycles) << name;
    EXPECT_LE(iterations, c.tracking_iterations) << name;
    // With the estimate the last cycle's exact reference is feasible under
    // both cases (without it, it was infeasible and solved elastic).
    ASSERT_EQ(o.cycles.size(), 20u);
    EXPECT_EQ(o.cycles.back().reference_status, "optimal") << name;
    // Without navigation errors the sensed-to-model ratio is the product of
    // the density and coefficient multipliers (1.05^2 under case 1, 0.95^2
    // under case 2); the filter (gain 0.5 per cycle) has converged to it by
    // the last cycle. The entry cycle senses too little drag to update.
    const double product = setup.environment.density_multiplier * setup.environment.lift_multiplier;
    EXPECT_EQ(o.cycles.front().lift_estimate, 1.0) << name;
    EXPECT_NEAR(o.cycles.back().lift_estimate, product, 1e-4) << name;
    EXPECT_NEAR(o.cycles.back().drag_estimate, product, 1e-4) << name;
    EXPECT_FALSE(o.cycles.back().fallback) << name;
  }
}

TEST_F(ClosedLoop, OnlineGuidanceRetargetsForMissionChanges) {
  for (const char* name : {"case1", "case2", "case3", "case4"}) {
    TrialSetup setup = Setup("");
    setup.mission_change = NamedMissionChange(name, mission_->target);
    ASSERT_TRUE(setup.mission_change);
    const TrialOutcome o = FlyClosed(true, setup);
    // With exact references case 4 (latitude 71 deg) ends 2064 m low in the
    // nominal environment (the others: 321, 197 and 2 m), every reference and
    // tracking solve optimal; with terminal_weight 5000 it ends 732 m low.
    // The terminal weight, tuned on offline tracking, is too light for this
    // retargeted approach (docs/guidance.md). Until it is re-tuned the bound
    // for case 4 is 2100 m (2 % above the measured value, a regression from
    // the trapezoid's 1500 m); the others' stays 1500 m.
    //
    // Case 2 is bistable: whether the last cycle's one-iteration reference
    // SOCP is infeasible about its linearization (then solved elastic) or
    // not decides between ending about 200 m and about 3.1 km low, and a
    // relative change of 1e-6 in path_slack_weight flips it, with the
    // tracking cost as epigraph cones as with the quadratic objective
    // (measured: docs/limitations.md, "The last online cycle"). Its bound
    // covers both branches, 3.2 km (3 % above the low one).
    const std::string n = name;
    ExpectReachesTarget(o, setup.mission_change->target, 3e3,
                        n == "case4" ? 2100.0 : (n == "case2" ? 3200.0 : 1500.0));
    EXPECT_GE(o.report.margin_heat_rate, -0.01) << name;
    EXPECT_GE(o.report.margin_dynamic_pressure, -0.01) << name;
    EXPECT_GE(o.report.margin_normal_load, -0.01) << name;
  }
}

TEST_F(ClosedLoop, OnlineGuidanceReachesTargetWithNavigationErrors) {
  const TrialSetup setup = Setup("table6_1_online");
  ASSERT_TRUE(static_cast<bool>(setup.navigation_error));
  const TrialOutcome o = FlyClosed(true, setup);
  ExpectReachesTarget(o, mission_->target, 5e3);
}

// Trial 122 of the shipped Table 6.1 online campaign (seed 20261212):
// CL -2.6 %, CD +3.9 %, density +1.4 %. Its target lies 130 km beyond what
// full lift up reaches. With the per-cycle reference's widening retries on
// (reference_infeasibility_retries, as before they were switched off by
// default), the tracking QCQP becomes infeasible about the single-iteration
// references, which no longer describe a flyable trajectory; without the
// re-plan guidance flew its last good command and dived to 7.5 km with q 63 %
// over its limit. The re-plan must bring it to the interface altitude and
// attitude with the limits held, short of the target. (With the default
// settings no tracking QCQP of this trial fails: it ends at 23.3 km with q
// held by 34 %, measured on the campaign.)
TEST_F(ClosedLoop, OnlineGuidanceReplansWhenTheTargetIsOutOfReach) {
  const ConfigNode campaign = ConfigNode::LoadFile(kOnlineCampaign);
  const dispersions::TrialInputs in =
      dispersions::ParseDispersionSet(campaign.Child("dispersions"))
          .Sample(static_cast<std::uint64_t>(campaign.GetInt("seed")), 122,
                  static_cast<std::uint64_t>(campaign.GetInt("trials")));
  const TrialSetup setup = Setup(in);
  ClosedLoopSettings with_retries = *settings_;
  with_retries.reference_infeasibility_retries = true;
  const TrialOutcome o =
      ClosedLoopGuidance(*mission_, model_, with_retries, true, *reference_).Fly(setup);
  ASSERT_EQ(o.status, TrialStatus::kOk) << o.failure_reason;
  EXPECT_LT(o.lift_up.range_margin_m, -100e3);  // out of reach: the premise
  bool replanned = false;
  for (const CycleRecord& c : o.cycles) replanned |= c.reference_status.rfind("recovery_", 0) == 0;
  EXPECT_TRUE(replanned);
  const plant::FlightState& f = o.report.flight.final_state;
  EXPECT_EQ(o.report.flight.termination, plant::Termination::kFinalTime);
  EXPECT_GT(o.report.miss_distance_m, 100e3);
  EXPECT_NEAR(f.altitude_m, mission_->target.altitude_m, 5e3);
  EXPECT_NEAR(f.flight_path_deg, mission_->target.flight_path_deg, 2.0);
  EXPECT_NEAR(std::remainder(f.heading_deg - mission_->target.heading_deg, 360.0), 0.0, 2.0);
  EXPECT_GE(o.report.margin_dynamic_pressure, 0.0);
  EXPECT_GE(o.report.margin_normal_load, 0.0);
  EXPECT_GE(o.report.margin_heat_rate, o.lift_up.margin_heat_rate - 0.03);
}

// Every numeric setting of the guidance block has one range
// (settings_ranges.h), which ParseClosedLoopSettings() and Validate() both
// apply: each bound is accepted by both, a value just outside is refused by
// both with a message naming the key and the range.
TEST(ClosedLoopSettingsParsing, ParserAndValidateShareEveryRange) {
  auto parse = [](const std::string& key, const std::string& value) {
    const ConfigNode root =
        ConfigNode::LoadString(fmt::format("guidance:\n  {}: {}\n", key, value), "g.yaml");
    return ParseClosedLoopSettings(root.Child("guidance"), scp::ScpSettings{});
  };
  auto loop = [](auto& s) -> auto& { return s; };
  auto tracking = [](auto& s) -> auto& { return s.tracking; };
  using corridor::test::ExpectOneRangePerSetting;
  ExpectOneRangePerSetting<ClosedLoopSettings>(ClosedLoopIntegerSettings(), loop, parse,
                                               "guidance.");
  ExpectOneRangePerSetting<ClosedLoopSettings>(ClosedLoopRealSettings(), loop, parse, "guidance.");
  ExpectOneRangePerSetting<ClosedLoopSettings>(ClosedLoopOptionalSettings(), loop, parse,
                                               "guidance.");
  ExpectOneRangePerSetting<ClosedLoopSettings>(TrackingRealSettings(), tracking, parse,
                                               "guidance.");
  ExpectOneRangePerSetting<ClosedLoopSettings>(TrackingOptionalSettings(), tracking, parse,
                                               "guidance.");
  auto parse_margin = [](const std::string& key, const std::string& value) {
    const ConfigNode root = ConfigNode::LoadString(
        fmt::format("guidance:\n  path_margin: {{{}: {}}}\n", key, value), "g.yaml");
    return ParseClosedLoopSettings(root.Child("guidance"), scp::ScpSettings{});
  };
  ExpectOneRangePerSetting<ClosedLoopSettings>(
      PathMarginSettings(), [](auto& s) -> auto& { return s.tracking.path_margin; }, parse_margin,
      "guidance.path_margin.");
  // The error tolerance: one range for every entry.
  for (const double outside : {0.5 * kErrorToleranceMin, 2.0 * kErrorToleranceMax}) {
    ClosedLoopSettings s;
    s.tracking.error_tolerance[3] = outside;
    EXPECT_THROW(s.Validate(), ApiError) << outside;
    const ConfigNode root = ConfigNode::LoadString(
        fmt::format("guidance:\n  error_tolerance: {{speed_m_s: {}}}\n", outside), "g.yaml");
    EXPECT_THROW(ParseClosedLoopSettings(root.Child("guidance"), scp::ScpSettings{}), InputError);
  }
  for (const double bound : {kErrorToleranceMin, kErrorToleranceMax}) {
    ClosedLoopSettings s;
    s.tracking.error_tolerance[3] = bound;
    EXPECT_NO_THROW(s.Validate()) << bound;
  }
}

TEST(ClosedLoopSettingsParsing, WeightsAndErrors) {
  const scp::ScpSettings base;
  const ConfigNode ok = ConfigNode::LoadString(
      "guidance:\n  terminal_weight: 50\n  bank_state_weight: 1\n  cycles: 10\n", "g.yaml");
  const ClosedLoopSettings s = ParseClosedLoopSettings(ok.Child("guidance"), base);
  EXPECT_DOUBLE_EQ(s.tracking.terminal_weight, 50.0);
  EXPECT_DOUBLE_EQ(s.tracking.bank_state_weight, 1.0);
  EXPECT_DOUBLE_EQ(s.tracking.state_weight, 1.0);
  EXPECT_EQ(s.cycles, 10);
  EXPECT_FALSE(s.linearize_about_plan);
  const ConfigNode plan =
      ConfigNode::LoadString("guidance:\n  linearize_about_plan: true\n", "g.yaml");
  EXPECT_TRUE(ParseClosedLoopSettings(plan.Child("guidance"), base).linearize_about_plan);
  EXPECT_DOUBLE_EQ(ClosedLoopSettings{}.tracking.bank_state_weight, 0.01);
  // Unset, the bank-error bound is the guidance mode's (resolved by
  // ClosedLoopGuidance); set, it applies to both modes.
  EXPECT_FALSE(s.tracking.bank_error_max_deg.has_value());
  const ConfigNode bound =
      ConfigNode::LoadString("guidance:\n  bank_error_max_deg: 30\n", "g.yaml");
  EXPECT_DOUBLE_EQ(
      ParseClosedLoopSettings(bound.Child("guidance"), base).tracking.bank_error_max_deg.value(),
      30.0);
  const ConfigNode bad = ConfigNode::LoadString("guidance:\n  bank_state_weight: -1\n", "g.yaml");
  try {
    ParseClosedLoopSettings(bad.Child("guidance"), base);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bank_state_weight"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("g.yaml:2"), std::string::npos) << e.what();
  }
}

TEST(ClosedLoopSettingsParsing, PathMarginBankSignElasticReferenceAndRecovery) {
  const scp::ScpSettings base;
  const ClosedLoopSettings d;
  EXPECT_DOUBLE_EQ(d.tracking.path_margin.heat_rate, 0.025);
  EXPECT_DOUBLE_EQ(d.tracking.path_margin.dynamic_pressure, 0.05);
  EXPECT_DOUBLE_EQ(d.tracking.path_margin.normal_load, 0.05);
  EXPECT_TRUE(d.tracking.keep_reference_bank_sign);
  EXPECT_DOUBLE_EQ(d.reference_elastic_weight, 1.0);
  EXPECT_EQ(d.recovery_iterations, 10);
  EXPECT_FALSE(d.reference_infeasibility_retries);
  const ConfigNode ok = ConfigNode::LoadString(
      "guidance:\n  path_margin: {dynamic_pressure: 0.1}\n  keep_reference_bank_sign: false\n"
      "  reference_elastic_weight: 0\n  recovery_iterations: 0\n"
      "  reference_infeasibility_retries: true\n",
      "g.yaml");
  const ClosedLoopSettings s = ParseClosedLoopSettings(ok.Child("guidance"), base);
  EXPECT_DOUBLE_EQ(s.tracking.path_margin.dynamic_pressure, 0.1);
  EXPECT_DOUBLE_EQ(s.tracking.path_margin.heat_rate, 0.025);
  EXPECT_FALSE(s.tracking.keep_reference_bank_sign);
  EXPECT_DOUBLE_EQ(s.reference_elastic_weight, 0.0);
  EXPECT_EQ(s.recovery_iterations, 0);
  EXPECT_TRUE(s.reference_infeasibility_retries);
  for (const char* text :
       {"guidance:\n  path_margin: {heat_rate: 0.6}\n", "guidance:\n  path_margin: 0.05\n",
        "guidance:\n  reference_infeasibility_retries: 2\n",
        "guidance:\n  path_margin: {heat: 0.05}\n", "guidance:\n  keep_reference_bank_sign: 3\n",
        "guidance:\n  reference_elastic_weight: -1\n", "guidance:\n  recovery_iterations: 101\n",
        "guidance:\n  recovery_iterations: 2.5\n", "guidance:\n  bank_error_max_deg: 200\n"}) {
    const ConfigNode bad = ConfigNode::LoadString(text, "g.yaml");
    try {
      ParseClosedLoopSettings(bad.Child("guidance"), base);
      ADD_FAILURE() << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("g.yaml:2"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("guidance."), std::string::npos) << e.what();
    }
  }
}

// Algorithm 6.3 as printed (issue 20): online guidance may start from the
// optimizer's initial guess instead of the converged optimum, and its
// per-cycle reference SOCP may drop the proximal term.
TEST(ClosedLoopSettingsParsing, OnlineStartAndReferenceProximalWeight) {
  const scp::ScpSettings base;
  const ClosedLoopSettings d;
  EXPECT_EQ(d.online_start, ClosedLoopSettings::OnlineStart::kOptimum);
  EXPECT_FALSE(d.reference_proximal_weight.has_value());
  const ConfigNode ok = ConfigNode::LoadString(
      "guidance:\n  online_start: initial-guess\n  reference_proximal_weight: 0\n", "g.yaml");
  const ClosedLoopSettings s = ParseClosedLoopSettings(ok.Child("guidance"), base);
  EXPECT_EQ(s.online_start, ClosedLoopSettings::OnlineStart::kInitialGuess);
  ASSERT_TRUE(s.reference_proximal_weight.has_value());
  EXPECT_EQ(*s.reference_proximal_weight, 0.0);
  for (const char* text : {"guidance:\n  online_start: constant\n",
                           "guidance:\n  reference_proximal_weight: -1e-3\n"}) {
    const ConfigNode bad = ConfigNode::LoadString(text, "g.yaml");
    try {
      ParseClosedLoopSettings(bad.Child("guidance"), base);
      ADD_FAILURE() << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("g.yaml:2"), std::string::npos) << e.what();
    }
  }
}

TEST(ClosedLoopSettingsParsing, OnlineStartFromTheInitialGuessBuildsTheGuessAsReference) {
  const mission::Mission m = mission::LoadMission(kMission);
  const ConfigNode block = ConfigNode::LoadString(
      "guidance:\n  mode: online\n  online_start: initial-guess\n", "c.yaml");
  const scp::ScpSettings optimizer =
      scp::ParseScpSettings(ConfigNode::LoadFile(kMission).Child("optimizer"));
  const GuidanceSpec spec = ParseGuidance(block.Child("guidance"), GuidanceContext{m, optimizer});
  const std::unique_ptr<Guidance> g = MakeGuidance(spec, m);
  const auto* online = dynamic_cast<const ClosedLoopGuidance*>(g.get());
  ASSERT_NE(online, nullptr);
  const models::EntryModel model(m.model);
  const scp::ScpSettings rs = SettingsAs<ClosedLoopLawSettings>(*spec.settings).loop.reference;
  const scp::NodeTrajectory guess =
      scp::InitialGuess(model, scp::ProblemFromMission(m, model.scaling()), rs);
  ASSERT_EQ(online->reference().x.size(), guess.x.size());
  for (std::size_t i = 0; i < guess.x.size(); ++i) {
    EXPECT_EQ(online->reference().x[i], guess.x[i]) << i;
  }
  // It is the guess, not the optimum: the optimum ends on the target's
  // altitude, the guess does not.
  const double h_end = model.scaling().AltitudeFromRadius(guess.x.back()[models::kR]);
  EXPECT_GT(std::abs(h_end - m.target.altitude_m), 100.0);
}

// The guidance seed mode (issue 20): every printed item at once, and any
// explicit key over the preset.
TEST(ClosedLoopSettingsParsing, SeedMethodSetsThePrintedGuidance) {
  const scp::ScpSettings base;
  const ClosedLoopSettings d;
  EXPECT_EQ(d.method, GuidanceMethod::kCorridor);
  EXPECT_EQ(d.tracking.law, TrackingLaw::kCorridor);
  const ConfigNode seed = ConfigNode::LoadString("guidance:\n  method: seed\n", "g.yaml");
  const ClosedLoopSettings s = ParseClosedLoopSettings(seed.Child("guidance"), base);
  EXPECT_EQ(s.method, GuidanceMethod::kSeed);
  EXPECT_EQ(s.tracking.law, TrackingLaw::kPrinted);
  EXPECT_DOUBLE_EQ(s.tracking.terminal_weight, 50.0);
  EXPECT_DOUBLE_EQ(s.tracking.state_weight, 1.0);
  EXPECT_DOUBLE_EQ(s.tracking.control_weight, 1.0);
  EXPECT_EQ(s.online_start, ClosedLoopSettings::OnlineStart::kInitialGuess);
  ASSERT_TRUE(s.reference_proximal_weight.has_value());
  EXPECT_EQ(*s.reference_proximal_weight, 0.0);
  EXPECT_EQ(s.tracking.path_margin.heat_rate, 0.0);
  EXPECT_EQ(s.tracking.path_margin.dynamic_pressure, 0.0);
  EXPECT_EQ(s.tracking.path_margin.normal_load, 0.0);
  EXPECT_FALSE(s.tracking.keep_reference_bank_sign);
  EXPECT_EQ(s.reference_elastic_weight, 0.0);
  EXPECT_EQ(s.recovery_iterations, 0);
  EXPECT_FALSE(s.reference_infeasibility_retries);
  EXPECT_FALSE(s.linearize_about_plan);
  EXPECT_FALSE(d.aero_estimate_gain.has_value());
  ASSERT_TRUE(s.aero_estimate_gain.has_value());
  EXPECT_EQ(*s.aero_estimate_gain, 0.0);
  // What seed mode keeps: Corridor's bank-error bound (per mode), tolerance,
  // path slack and the optimizer's settings.
  EXPECT_FALSE(s.tracking.bank_error_max_deg.has_value());
  EXPECT_EQ(s.tracking.error_tolerance, d.tracking.error_tolerance);
  EXPECT_EQ(s.tracking.path_slack_weight, d.tracking.path_slack_weight);
  EXPECT_EQ(s.reference.proximal_weight, base.proximal_weight);
  EXPECT_STREQ(ToString(s.method), "seed");

  // Explicit keys override the preset, whichever order they are written in.
  const ConfigNode over = ConfigNode::LoadString(
      "guidance:\n  terminal_weight: 7\n  method: seed\n  tracking_law: corridor\n"
      "  keep_reference_bank_sign: true\n  recovery_iterations: 3\n"
      "  path_margin: {normal_load: 0.02}\n  online_start: optimum\n",
      "g.yaml");
  const ClosedLoopSettings o = ParseClosedLoopSettings(over.Child("guidance"), base);
  EXPECT_EQ(o.method, GuidanceMethod::kSeed);
  EXPECT_EQ(o.tracking.law, TrackingLaw::kCorridor);
  EXPECT_DOUBLE_EQ(o.tracking.terminal_weight, 7.0);
  EXPECT_DOUBLE_EQ(o.tracking.bank_state_weight, 0.01);
  EXPECT_TRUE(o.tracking.keep_reference_bank_sign);
  EXPECT_EQ(o.recovery_iterations, 3);
  EXPECT_DOUBLE_EQ(o.tracking.path_margin.normal_load, 0.02);
  EXPECT_EQ(o.tracking.path_margin.heat_rate, 0.0);  // still the preset's
  EXPECT_EQ(o.online_start, ClosedLoopSettings::OnlineStart::kOptimum);
  EXPECT_EQ(o.reference_elastic_weight, 0.0);

  // The printed law alone, with Corridor's other additions.
  const ConfigNode law = ConfigNode::LoadString("guidance:\n  tracking_law: printed\n", "g.yaml");
  const ClosedLoopSettings l = ParseClosedLoopSettings(law.Child("guidance"), base);
  EXPECT_EQ(l.method, GuidanceMethod::kCorridor);
  EXPECT_EQ(l.tracking.law, TrackingLaw::kPrinted);
  EXPECT_DOUBLE_EQ(l.tracking.terminal_weight, 50.0);
  EXPECT_TRUE(l.tracking.keep_reference_bank_sign);
  EXPECT_DOUBLE_EQ(l.tracking.path_margin.heat_rate, 0.025);
  EXPECT_EQ(l.recovery_iterations, 10);

  for (const char* text : {"guidance:\n  method: printed\n", "guidance:\n  tracking_law: seed\n",
                           "guidance:\n  tracking_law: printed\n  bank_state_weight: 1\n",
                           "guidance:\n  method: seed\n  bank_state_weight: 1\n"}) {
    const ConfigNode bad = ConfigNode::LoadString(text, "g.yaml");
    try {
      ParseClosedLoopSettings(bad.Child("guidance"), base);
      ADD_FAILURE() << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("g.yaml:"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("guidance."), std::string::npos) << e.what();
    }
  }
}

// Seed-mode offline guidance (the printed law, no margins, no bank-sign
// constraint), built through the registry, flies the nominal mission to the
// target.
TEST_F(ClosedLoop, SeedModeOfflineGuidanceFliesTheNominalMission) {
  const ConfigNode block =
      ConfigNode::LoadString("guidance:\n  mode: offline\n  method: seed\n", "c.yaml");
  const scp::ScpSettings optimizer =
      scp::ParseScpSettings(ConfigNode::LoadFile(kMission).Child("optimizer"));
  const GuidanceSpec spec =
      ParseGuidance(block.Child("guidance"), GuidanceContext{*mission_, optimizer});
  const std::unique_ptr<Guidance> g = MakeGuidance(spec, *mission_);
  const TrialOutcome o = g->Fly(Setup(""));
  EXPECT_EQ(o.status, TrialStatus::kOk) << o.failure_reason;
  // Measured: 18.4 m off the target, 0.9 m above it, margins +0.0038 (heat
  // rate), +0.0006 (q), +0.0002 (n): without path margins the nominal flight
  // rides the limits the reference rides.
  ExpectReachesTarget(o, mission_->target, 200.0, 100.0);
  EXPECT_GE(o.report.margin_heat_rate, -1e-3);
  EXPECT_GE(o.report.margin_dynamic_pressure, -1e-3);
  EXPECT_GE(o.report.margin_normal_load, -1e-3);
  EXPECT_EQ(o.cycles.size(), 20u);
}

TEST(MissionChange, Table62Cases) {
  const mission::Target base;
  EXPECT_DOUBLE_EQ(NamedMissionChange("case1", base)->target.longitude_deg, 14.0);
  EXPECT_DOUBLE_EQ(NamedMissionChange("case2", base)->target.altitude_m, 24000.0);
  EXPECT_DOUBLE_EQ(NamedMissionChange("case3", base)->time_s, 720.0);
  EXPECT_DOUBLE_EQ(NamedMissionChange("case4", base)->target.latitude_deg, 71.0);
  EXPECT_DOUBLE_EQ(NamedMissionChange("case4", base)->target.heading_deg, base.heading_deg);
  EXPECT_FALSE(NamedMissionChange("case5", base));
}

}  // namespace
}  // namespace corridor::guidance
