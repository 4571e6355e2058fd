#include "montecarlo/record.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/common/error.h"
#include "montecarlo/journal.h"
#include "tests/montecarlo/record_samples.h"

namespace corridor::montecarlo {
namespace {

using testing::ExpectSameRecord;
using testing::SampleCycle;
using testing::SampleRecord;

// The store schema's /trials and /cycles columns (docs/store-schema.md),
// written out by hand: the tables must name exactly these, with these units.
TEST(RecordTables, NameTheSchemaColumnsWithTheirUnits) {
  std::vector<std::pair<std::string, std::string>> trials;
  for (const auto& f : TrialFields()) trials.emplace_back(f.name, f.units ? f.units : "");
  for (const auto& c : TrialDoubleColumns()) trials.emplace_back(c.name, c.units);
  const std::vector<std::pair<std::string, std::string>> expected_trials = {
      {"trial_index", ""},
      {"status", ""},
      {"failure_reason", ""},
      {"solver_calls", ""},
      {"solver_failures", ""},
      {"final_time_s", "s"},
      {"final_altitude_m", "m"},
      {"final_longitude_deg", "deg"},
      {"final_latitude_deg", "deg"},
      {"final_speed_m_s", "m/s"},
      {"final_flight_path_deg", "deg"},
      {"final_heading_deg", "deg"},
      {"miss_distance_m", "m"},
      {"altitude_error_m", "m"},
      {"flight_path_error_deg", "deg"},
      {"heading_error_deg", "deg"},
      {"peak_heat_rate_W_m2", "W/m^2"},
      {"peak_dynamic_pressure_Pa", "Pa"},
      {"peak_normal_load_g", "g"},
      {"heat_load_J_m2", "J/m^2"},
      {"margin_heat_rate", "1"},
      {"margin_dynamic_pressure", "1"},
      {"margin_normal_load", "1"},
      {"lift_up_margin_heat_rate", "1"},
      {"lift_up_range_margin_m", "m"},
      {"termination_code", "1"},
      {"solver_time_max_s", "s"},
      {"solver_time_total_s", "s"},
      {"wall_time_s", "s"},
  };
  EXPECT_EQ(trials, expected_trials);

  std::vector<std::pair<std::string, std::string>> cycles;
  for (const auto& f : CycleFields()) cycles.emplace_back(f.name, f.units ? f.units : "");
  const std::vector<std::pair<std::string, std::string>> expected_cycles = {
      {"cycle", ""},
      {"time_s", "s"},
      {"reference_solve_s", "s"},
      {"reference_iterations", ""},
      {"reference_status", ""},
      {"tracking_solve_s", "s"},
      {"tracking_iterations", ""},
      {"tracking_status", ""},
      {"fallback", ""},
      {"lift_estimate", "1"},
      {"drag_estimate", "1"},
  };
  EXPECT_EQ(cycles, expected_cycles);
  // The journal payloads encode these tables in this order: a change to
  // them must come with a new payload version, so that a resume refuses a
  // journal of the old layout instead of reading it as a torn tail.
  EXPECT_EQ(kPayloadVersion, 6u);
}

TEST(RecordTables, TimingColumnsAreTheSolveAndWallTimes) {
  std::set<std::string> timing;
  for (const auto& c : TrialDoubleColumns()) {
    if (TrialRecord::IsTimingColumn(c.name)) timing.insert(c.name);
  }
  for (const auto& f : CycleFields()) {
    if (TrialRecord::IsTimingColumn(f.name)) timing.insert(f.name);
  }
  const std::set<std::string> expected = {"solver_time_max_s", "solver_time_total_s", "wall_time_s",
                                          "reference_solve_s", "tracking_solve_s"};
  EXPECT_EQ(timing, expected);
  EXPECT_FALSE(TrialRecord::IsTimingColumn("trial_index"));
  EXPECT_FALSE(TrialRecord::IsTimingColumn("no_such_column"));
}

// MakeRecord takes every double column from the outcome field it names.
TEST(MakeRecord, TakesEachColumnFromTheOutcomeFieldItNames) {
  guidance::TrialOutcome o;
  o.status = guidance::TrialStatus::kFallback;
  o.failure_reason = "kept the last command";
  plant::FlightState& f = o.report.flight.final_state;
  f.time_s = 1600.5;
  f.altitude_m = 25001.0;
  f.longitude_deg = 12.01;
  f.latitude_deg = 69.99;
  f.speed_m_s = 640.25;
  f.flight_path_deg = -9.75;
  f.heading_deg = 90.5;
  o.report.flight.termination = plant::Termination::kTerminalAltitude;
  o.report.miss_distance_m = 1234.5;
  o.report.altitude_error_m = 1.0;
  o.report.flight_path_error_deg = 0.25;
  o.report.heading_error_deg = 0.5;
  o.report.flight.heat_rate_W_m2.value = 1.51e6;
  o.report.flight.dynamic_pressure_Pa.value = 17999.0;
  o.report.flight.normal_load_g.value = 2.25;
  o.report.flight.heat_load_J_m2 = 1.05e9;
  o.report.margin_heat_rate = 0.0066;
  o.report.margin_dynamic_pressure = 0.00005;
  o.report.margin_normal_load = 0.1;
  o.lift_up.margin_heat_rate = 0.004;
  o.lift_up.range_margin_m = -5.0e3;
  o.solver_time_max_s = 0.125;
  o.solver_time_total_s = 2.5;
  o.wall_time_s = 3.75;
  o.solver_calls = 21;
  o.solver_failures = 1;
  o.cycles = {SampleCycle(0), SampleCycle(1)};
  o.trajectory.time_s = {0.0, 1.0};

  const TrialRecord r = MakeRecord(17, {0.5, -0.5}, guidance::TrialOutcome(o), false);
  EXPECT_EQ(r.trial_index, 17);
  EXPECT_EQ(r.status, static_cast<int>(guidance::TrialStatus::kFallback));
  EXPECT_EQ(r.failure_reason, "kept the last command");
  EXPECT_EQ(r.solver_calls, 21);
  EXPECT_EQ(r.solver_failures, 1);
  EXPECT_EQ(r.inputs, (std::vector<double>{0.5, -0.5}));
  ASSERT_EQ(r.cycles.size(), 2u);
  EXPECT_EQ(r.cycles[1].tracking_status, o.cycles[1].tracking_status);
  EXPECT_FALSE(r.trajectory.has_value());
  const std::vector<std::pair<const char*, double>> expected = {
      {"final_time_s", 1600.5},
      {"final_altitude_m", 25001.0},
      {"final_longitude_deg", 12.01},
      {"final_latitude_deg", 69.99},
      {"final_speed_m_s", 640.25},
      {"final_flight_path_deg", -9.75},
      {"final_heading_deg", 90.5},
      {"miss_distance_m", 1234.5},
      {"altitude_error_m", 1.0},
      {"flight_path_error_deg", 0.25},
      {"heading_error_deg", 0.5},
      {"peak_heat_rate_W_m2", 1.51e6},
      {"peak_dynamic_pressure_Pa", 17999.0},
      {"peak_normal_load_g", 2.25},
      {"heat_load_J_m2", 1.05e9},
      {"margin_heat_rate", 0.0066},
      {"margin_dynamic_pressure", 0.00005},
      {"margin_normal_load", 0.1},
      {"lift_up_margin_heat_rate", 0.004},
      {"lift_up_range_margin_m", -5.0e3},
      {"termination_code", 5.0},
      {"solver_time_max_s", 0.125},
      {"solver_time_total_s", 2.5},
      {"wall_time_s", 3.75},
  };
  ASSERT_EQ(r.values.size(), expected.size());
  for (const auto& [name, value] : expected) EXPECT_EQ(r.Value(name), value) << name;
  EXPECT_EQ(r.Value("margin_min"), 0.00005);
  EXPECT_THROW(r.Value("no_such_column"), ApiError);

  const TrialRecord kept = MakeRecord(17, {}, guidance::TrialOutcome(o), true);
  ASSERT_TRUE(kept.trajectory.has_value());
  EXPECT_EQ(kept.trajectory->time_s, (std::vector<double>{0.0, 1.0}));
}

TEST(EncodeRecord, DecodesToTheSameRecordInEveryField) {
  for (const bool with_trajectory : {false, true}) {
    const TrialRecord r = SampleRecord(42, 3, with_trajectory);
    const TrialRecord back = DecodeRecord(EncodeRecord(r));
    ExpectSameRecord(back, r);
  }
}

TEST(EncodeRecord, NoCyclesAndEmptyStringsRoundTrip) {
  TrialRecord r = SampleRecord(0, 0, false);
  r.failure_reason.clear();
  const TrialRecord back = DecodeRecord(EncodeRecord(r));
  ExpectSameRecord(back, r);
}

TEST(DecodeRecord, RejectsTruncatedTrailingAndForeignPayloads) {
  const std::string payload = EncodeRecord(SampleRecord(5, 2, true));
  for (const std::size_t cut :
       {std::size_t{0}, std::size_t{3}, std::size_t{40}, payload.size() / 2, payload.size() - 1}) {
    EXPECT_THROW(DecodeRecord(payload.substr(0, cut)), std::runtime_error) << cut;
  }
  EXPECT_THROW(DecodeRecord(payload + "x"), std::runtime_error);
  std::string other_version = payload;
  other_version[0] = static_cast<char>(other_version[0] + 1);
  EXPECT_THROW(DecodeRecord(other_version), std::runtime_error);
}

// The JSON of a cycle, written out by hand from the sample's values.
TEST(CycleJson, HasEveryFieldUnderItsStoreName) {
  const guidance::CycleRecord c = SampleCycle(4);
  const nlohmann::json expected = {{"cycle", c.cycle},
                                   {"time_s", c.time_s},
                                   {"reference_solve_s", c.reference_solve_s},
                                   {"reference_iterations", c.reference_iterations},
                                   {"reference_status", c.reference_status},
                                   {"tracking_solve_s", c.tracking_solve_s},
                                   {"tracking_iterations", c.tracking_iterations},
                                   {"tracking_status", c.tracking_status},
                                   {"fallback", c.fallback},
                                   {"lift_estimate", c.lift_estimate},
                                   {"drag_estimate", c.drag_estimate}};
  EXPECT_EQ(CycleJson(c), expected);
  EXPECT_TRUE(CycleJson(c)["fallback"].is_boolean());
}

}  // namespace
}  // namespace corridor::montecarlo
