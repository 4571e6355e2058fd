// End-to-end tests of `corridor simulate` (cli/simulate_command.cc): the JSON
// flight summary of the contract and its physics on the benchmark mission, the
// /trajectory group written by --out, and bad input (flags, missing or
// malformed mission files) exiting 2 with a message naming the file and field
// and leaving no output file behind.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "core/h5/h5.h"
#include "core/mission/mission.h"
#include "core/models/entry_dynamics.h"
#include "core/plant/bank_command.h"
#include "core/plant/plant.h"
#include "tests/cli/cli_test_util.h"

namespace corridor::cli::test {
namespace {

// Benchmark values (configs/missions/rlv-entry.yaml and
// shared/reference/rlv-entry-benchmark.md).
constexpr double kEarthRadius_m = 6378000.0;
constexpr double kFlightTime_s = 1600.0;
constexpr double kTargetLongitude_deg = 12.0;
constexpr double kTargetLatitude_deg = 70.0;
constexpr double kHeatRateCoefficient = 1.65e-4;
constexpr double kEntryAltitude_m = 100000.0;
constexpr double kEntrySpeed_m_s = 7450.0;
constexpr double kEntryFlightPath_deg = -0.5;
constexpr double kDensityAt100km_kg_m3 = 5.604e-7;  // US76, geometric altitude
// Full lift up (bank 0) peaks at 1513.5 kW/m^2 near t = 223 s.
constexpr double kBank0PeakHeatRate_W_m2 = 1513.5e3;
constexpr double kBank0PeakTime_s = 223.0;

RunResult Simulate(const std::vector<std::string>& extra) {
  std::vector<std::string> args = {"simulate", MissionPath()};
  args.insert(args.end(), extra.begin(), extra.end());
  return RunCorridor(args);
}

// Runs `simulate --json` and returns the parsed object (null on failure).
nlohmann::json SimulateJson(double bank_deg, const std::string& out = "") {
  std::vector<std::string> extra = {"--bank-deg", std::to_string(bank_deg), "--json"};
  if (!out.empty()) {
    extra.push_back("--out");
    extra.push_back(out);
  }
  const RunResult r = Simulate(extra);
  EXPECT_EQ(r.exit_code, 0) << r;
  return ParseOneObject(r.out);
}

double Final(const nlohmann::json& j, const std::string& key) {
  return j.at("final").at(key).get<double>();
}

double Peak(const nlohmann::json& j, const std::string& key) {
  return j.at("peaks").at(key).get<double>();
}

TEST(SimulateCommand, JsonHasTheContractKeys) {
  const nlohmann::json j = SimulateJson(30.0);
  ASSERT_TRUE(j.is_object());
  ExpectFlightSummaryKeys(j);
  EXPECT_EQ(j["status"], "final_time");
  EXPECT_DOUBLE_EQ(Final(j, "time_s"), kFlightTime_s);
  EXPECT_GT(j["timing"]["total_s"].get<double>(), 0.0);
  EXPECT_GE(j["timing"]["solver_s"].get<double>(), 0.0);
  EXPECT_LE(j["timing"]["solver_s"].get<double>(), j["timing"]["total_s"].get<double>());
}

TEST(SimulateCommand, JsonValuesAreThePlantsFlight) {
  const nlohmann::json j = SimulateJson(30.0);
  ASSERT_TRUE(j.is_object());
  // Reference: the same mission flown in this process by the CVODE plant
  // (tested against an independent Runge-Kutta integration in
  // tests/core/plant) under the same constant bank. The command adds nothing
  // but the summary, and JSON prints doubles so that they read back exactly,
  // so every reported value equals the plant's bit for bit.
  const mission::Mission m = mission::LoadMission(MissionPath());
  const models::EntryModel model(m.model);
  const plant::FlightSummary f =
      plant::Fly(model, {}, m.plant, m.entry, plant::BankCommand::Constant(30.0), m.flight_time_s);
  ASSERT_TRUE(f.ok()) << f.message;
  EXPECT_EQ(Final(j, "time_s"), f.final_state.time_s);
  EXPECT_EQ(Final(j, "altitude_m"), f.final_state.altitude_m);
  EXPECT_EQ(Final(j, "longitude_deg"), f.final_state.longitude_deg);
  EXPECT_EQ(Final(j, "latitude_deg"), f.final_state.latitude_deg);
  EXPECT_EQ(Final(j, "speed_m_s"), f.final_state.speed_m_s);
  EXPECT_EQ(Final(j, "flight_path_deg"), f.final_state.flight_path_deg);
  EXPECT_EQ(Final(j, "heading_deg"), f.final_state.heading_deg);
  EXPECT_EQ(Peak(j, "heat_rate_W_m2"), f.heat_rate_W_m2.value);
  EXPECT_EQ(Peak(j, "dynamic_pressure_Pa"), f.dynamic_pressure_Pa.value);
  EXPECT_EQ(Peak(j, "normal_load_g"), f.normal_load_g.value);
  EXPECT_EQ(j["heat_load_J_m2"].get<double>(), f.heat_load_J_m2);
  // The margins are 1 - peak / limit with the mission's limits.
  EXPECT_DOUBLE_EQ(j["margins"]["heat_rate"].get<double>(),
                   1.0 - f.heat_rate_W_m2.value / m.limits.heat_rate_W_m2);
  EXPECT_DOUBLE_EQ(j["margins"]["normal_load"].get<double>(),
                   1.0 - f.normal_load_g.value / m.limits.normal_load_g);
  // The heat load is at most peak heat rate x flight time.
  EXPECT_LT(j["heat_load_J_m2"].get<double>(), Peak(j, "heat_rate_W_m2") * kFlightTime_s);
  // The miss distance is the great-circle distance from the final position to
  // the target, on the mission's sphere.
  const double miss =
      GreatCircle_m(kEarthRadius_m, Final(j, "longitude_deg"), Final(j, "latitude_deg"),
                    kTargetLongitude_deg, kTargetLatitude_deg);
  EXPECT_NEAR(j["miss_distance_m"].get<double>(), miss, 1e-6 * miss + 1e-3);
}

TEST(SimulateCommand, BankZeroReproducesTheBenchmarkHeatPulse) {
  ScratchDir dir;
  const std::string out = dir.File("bank0.h5");
  const nlohmann::json j = SimulateJson(0.0, out);
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(j["status"], "final_time");
  EXPECT_NEAR(Peak(j, "heat_rate_W_m2"), kBank0PeakHeatRate_W_m2, 1e-3 * kBank0PeakHeatRate_W_m2);
  // Pure lift up flies in the plane of the entry state, apart from the Earth's
  // rotation: the final longitude stays small.
  EXPECT_LT(std::abs(Final(j, "longitude_deg")), kTargetLongitude_deg);

  const h5::File file = h5::File::Open(out);
  const std::vector<double> t = file.ReadDataset<double>("/trajectory/time_s");
  const std::vector<double> q = file.ReadDataset<double>("/trajectory/heat_rate_W_m2");
  ASSERT_EQ(t.size(), q.size());
  ASSERT_FALSE(q.empty());
  const auto peak = std::max_element(q.begin(), q.end());
  const double peak_time = t[static_cast<std::size_t>(peak - q.begin())];
  EXPECT_NEAR(peak_time, kBank0PeakTime_s, 2.0);
}

TEST(SimulateCommand, BankSignTurnsTheVehicle) {
  const nlohmann::json level = SimulateJson(0.0);
  const nlohmann::json right = SimulateJson(30.0);
  const nlohmann::json left = SimulateJson(-30.0);
  ASSERT_TRUE(level.is_object() && right.is_object() && left.is_object());
  // Positive bank rolls the lift vector to the right of a northbound vehicle
  // (heading is clockwise from north): it turns east.
  EXPECT_GT(Final(right, "longitude_deg"), Final(level, "longitude_deg") + 1.0);
  EXPECT_LT(Final(left, "longitude_deg"), Final(level, "longitude_deg") - 1.0);
  EXPECT_GT(Final(right, "heading_deg"), Final(level, "heading_deg"));
  EXPECT_LT(Final(left, "heading_deg"), Final(level, "heading_deg"));
  // Less vertical lift: the vehicle sinks deeper, heats more, ends lower.
  for (const nlohmann::json* banked : {&right, &left}) {
    EXPECT_GT(Peak(*banked, "heat_rate_W_m2"), Peak(level, "heat_rate_W_m2"));
    EXPECT_GT(Peak(*banked, "dynamic_pressure_Pa"), Peak(level, "dynamic_pressure_Pa"));
    EXPECT_LT(Final(*banked, "altitude_m"), Final(level, "altitude_m"));
  }
}

TEST(SimulateCommand, OutWritesTheTrajectoryEndingAtTheFinalState) {
  ScratchDir dir;
  const std::string out = dir.File("flight.h5");
  const nlohmann::json j = SimulateJson(30.0, out);
  ASSERT_TRUE(j.is_object());
  // Only the file itself: no temporary left beside it.
  EXPECT_EQ(dir.Entries(), std::vector<std::string>{"flight.h5"});

  const h5::File file = h5::File::Open(out);
  ASSERT_TRUE(file.IsGroup("/trajectory"));
  const std::vector<std::pair<std::string, std::string>> columns = {
      {"time_s", "s"},
      {"altitude_m", "m"},
      {"longitude_deg", "deg"},
      {"latitude_deg", "deg"},
      {"speed_m_s", "m/s"},
      {"flight_path_deg", "deg"},
      {"heading_deg", "deg"},
      {"bank_deg", "deg"},
      {"bank_rate_deg_s", "deg/s"},
      {"heat_rate_W_m2", "W/m^2"},
      {"dynamic_pressure_Pa", "Pa"},
      {"normal_load_g", "g"},
  };
  std::map<std::string, std::vector<double>> data;
  for (const auto& [name, units] : columns) {
    const std::string path = "/trajectory/" + name;
    ASSERT_TRUE(file.IsDataset(path)) << path;
    const h5::Dataset dataset = file.OpenDataset(path);
    EXPECT_EQ(dataset.Rank(), 1) << path;
    EXPECT_EQ(dataset.Units(), units) << path;
    data[name] = dataset.Read<double>();
  }
  const std::vector<double>& t = data["time_s"];
  ASSERT_GE(t.size(), 100u);
  for (const auto& [name, values] : data) EXPECT_EQ(values.size(), t.size()) << name;
  EXPECT_EQ(t.front(), 0.0);
  EXPECT_TRUE(std::is_sorted(t.begin(), t.end()));
  EXPECT_EQ(std::adjacent_find(t.begin(), t.end()), t.end()) << "time_s repeats a sample";

  // The last sample is the JSON's final state, the first the mission's entry.
  for (const std::string& key : FinalStateKeys()) {
    EXPECT_DOUBLE_EQ(data[key].back(), Final(j, key)) << key;
  }
  EXPECT_DOUBLE_EQ(data["altitude_m"].front(), kEntryAltitude_m);
  EXPECT_DOUBLE_EQ(data["speed_m_s"].front(), kEntrySpeed_m_s);
  EXPECT_DOUBLE_EQ(data["flight_path_deg"].front(), kEntryFlightPath_deg);
  EXPECT_DOUBLE_EQ(data["longitude_deg"].front(), 0.0);
  EXPECT_DOUBLE_EQ(data["latitude_deg"].front(), 0.0);
  EXPECT_DOUBLE_EQ(data["heading_deg"].front(), 0.0);
  // The actuator starts from the entry bank (0) and settles on the command.
  EXPECT_DOUBLE_EQ(data["bank_deg"].front(), 0.0);
  EXPECT_NEAR(data["bank_deg"].back(), 30.0, 1e-6);
  for (const double rate : data["bank_rate_deg_s"]) EXPECT_LE(std::abs(rate), 10.0 + 1e-9);

  // Path quantities at entry, from the models in the benchmark page.
  const double q0 =
      kHeatRateCoefficient * std::sqrt(kDensityAt100km_kg_m3) * std::pow(kEntrySpeed_m_s, 3.15);
  EXPECT_NEAR(data["heat_rate_W_m2"].front(), q0, 1e-3 * q0);
  const double p0 = 0.5 * kDensityAt100km_kg_m3 * kEntrySpeed_m_s * kEntrySpeed_m_s;
  EXPECT_NEAR(data["dynamic_pressure_Pa"].front(), p0, 1e-3 * p0);

  // The peaks bound the sampled columns and are reached between samples.
  const std::vector<std::pair<std::string, std::string>> peaks = {
      {"heat_rate_W_m2", "heat_rate_W_m2"},
      {"dynamic_pressure_Pa", "dynamic_pressure_Pa"},
      {"normal_load_g", "normal_load_g"}};
  for (const auto& [column, key] : peaks) {
    const double sampled = *std::max_element(data[column].begin(), data[column].end());
    const double peak = Peak(j, key);
    EXPECT_LE(sampled, peak * (1.0 + 1e-12)) << key;
    EXPECT_GE(sampled, peak * (1.0 - 1e-3)) << key;
  }
  // The heat load is the time integral of the heat rate.
  double integral = 0.0;
  const std::vector<double>& heat = data["heat_rate_W_m2"];
  for (std::size_t i = 1; i < t.size(); ++i)
    integral += 0.5 * (heat[i] + heat[i - 1]) * (t[i] - t[i - 1]);
  EXPECT_NEAR(j["heat_load_J_m2"].get<double>(), integral, 1e-3 * integral);
}

TEST(SimulateCommand, TextOutputWithoutJson) {
  ScratchDir dir;
  const std::string out = dir.File("text.h5");
  const RunResult r = Simulate({"--bank-deg", "0", "--out", out});
  EXPECT_EQ(r.exit_code, 0) << r;
  EXPECT_FALSE(r.out.empty()) << r;
  EXPECT_NE(r.out.front(), '{') << r;
  EXPECT_NE(r.out.find("heat rate"), std::string::npos) << r;
  EXPECT_NE(r.out.find(out), std::string::npos) << "the text names the file written\n" << r;
  EXPECT_TRUE(fs::exists(out));
}

TEST(SimulateCommand, NegativeBankIsAccepted) {
  const RunResult r = Simulate({"--bank-deg=-45", "--json"});
  EXPECT_EQ(r.exit_code, 0) << r;
  const nlohmann::json j = ParseOneObject(r.out);
  ASSERT_TRUE(j.is_object());
  EXPECT_NEAR(Final(j, "bank_deg"), -45.0, 1e-9);
}

// A failure of the integrator (here: too few steps allowed) is a run-time
// failure, exit 3; --json still prints exactly one object saying so.
TEST(SimulateCommand, IntegratorFailureExitsThree) {
  ScratchDir dir;
  const std::string mission = dir.File("few-steps.yaml");
  WriteText(mission, ReplaceLine(ReadText(MissionPath()), "  output_step_s: 1.0",
                                 "  output_step_s: 1.0\n  max_steps: 10"));
  const RunResult r = RunCorridor({"simulate", mission, "--bank-deg", "0", "--json"});
  EXPECT_EQ(r.exit_code, 3) << r;
  const nlohmann::json j = ParseOneObject(r.out);
  ASSERT_TRUE(j.is_object());
  ASSERT_TRUE(j["status"].is_string());
  EXPECT_NE(j["status"], "final_time");
  EXPECT_LT(Final(j, "time_s"), kFlightTime_s);
}

// A dispersed trial: the sampled inputs are reported, change the flight, and
// depend on --seed only (the same seed flies the same trial).
TEST(SimulateCommand, DispersionIsAppliedAndReproducible) {
  const nlohmann::json nominal = SimulateJson(0.0);
  auto dispersed = [](const std::string& seed) {
    const RunResult r =
        Simulate({"--bank-deg", "0", "--dispersion", "table6_1", "--seed", seed, "--json"});
    EXPECT_EQ(r.exit_code, 0) << r;
    return ParseOneObject(r.out);
  };
  const nlohmann::json a = dispersed("1");
  const nlohmann::json again = dispersed("1");
  const nlohmann::json b = dispersed("2");
  ASSERT_TRUE(nominal.is_object() && a.is_object() && again.is_object() && b.is_object());
  ExpectFlightSummaryKeys(a);
  ASSERT_TRUE(a.contains("inputs"));
  ASSERT_TRUE(a["inputs"].is_object());
  EXPECT_FALSE(a["inputs"].empty());
  for (const auto& item : a["inputs"].items()) EXPECT_TRUE(item.value().is_number()) << item.key();
  EXPECT_EQ(a["inputs"], again["inputs"]);
  EXPECT_EQ(a["final"], again["final"]);
  EXPECT_EQ(a["peaks"], again["peaks"]);
  EXPECT_NE(a["inputs"], b["inputs"]);
  EXPECT_NE(Final(a, "altitude_m"), Final(nominal, "altitude_m"));
  EXPECT_NE(Final(a, "altitude_m"), Final(b, "altitude_m"));
}

// --- guidance modes (each optimizes the nominal reference first, ~3 s) -----

// `simulate MISSION --out F --json` (open loop, no --bank-deg), run once.
struct ReferenceFlight {
  ScratchDir dir;
  std::string out = dir.File("reference.h5");
  RunResult run = RunCorridor({"simulate", MissionPath(), "--json", "--out", out});
};

const ReferenceFlight& OpenLoopReference() {
  static const ReferenceFlight flight;
  return flight;
}

// Without --bank-deg, open-loop flight flies the optimized reference's bank
// history: it ends near the target although nothing corrects it.
TEST(SimulateGuidance, OpenLoopFliesTheOptimizedReference) {
  const ReferenceFlight& flight = OpenLoopReference();
  ASSERT_EQ(flight.run.exit_code, 0) << flight.run;
  const nlohmann::json j = ParseOneObject(flight.run.out);
  ASSERT_TRUE(j.is_object());
  ExpectFlightSummaryKeys(j);
  EXPECT_EQ(j["status"], "final_time");
  EXPECT_DOUBLE_EQ(Final(j, "time_s"), kFlightTime_s);
  EXPECT_NEAR(Final(j, "altitude_m"), 25000.0, 5000.0);
  EXPECT_LT(j["miss_distance_m"].get<double>(), 50e3);
  // The reference holds the heat-rate limit up to the open-loop drift.
  EXPECT_LT(Peak(j, "heat_rate_W_m2"), 1.52e6 * 1.01);

  const h5::File file = h5::File::Open(flight.out);
  for (const std::string& key : FinalStateKeys()) {
    const std::vector<double> column = file.ReadDataset<double>("/trajectory/" + key);
    ASSERT_FALSE(column.empty()) << key;
    EXPECT_DOUBLE_EQ(column.back(), Final(j, key)) << key;
  }
  // A real bank history, inside the mission's limits, not a constant.
  const std::vector<double> bank = file.ReadDataset<double>("/trajectory/bank_deg");
  const auto [lowest, highest] = std::minmax_element(bank.begin(), bank.end());
  EXPECT_GT(*highest - *lowest, 10.0);
  EXPECT_LE(std::max(-*lowest, *highest), 80.0 + 1e-6);
}

// Offline guidance tracks the reference in closed loop: the JSON carries one
// solver record per guidance cycle, and the feedback lands closer to the
// target than the same reference flown open loop.
TEST(SimulateGuidance, OfflineGuidanceRecordsCyclesAndStaysNearTheTarget) {
  const RunResult r = RunCorridor({"simulate", MissionPath(), "--guidance", "offline", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r;
  const nlohmann::json j = ParseOneObject(r.out);
  ASSERT_TRUE(j.is_object());
  ExpectFlightSummaryKeys(j);
  EXPECT_EQ(j["status"], "final_time");
  ASSERT_TRUE(j.contains("cycles"));
  ASSERT_TRUE(j["cycles"].is_array());
  EXPECT_FALSE(j["cycles"].empty());
  double previous_time = -1.0;
  for (const nlohmann::json& cycle : j["cycles"]) {
    ExpectFiniteNumbers(cycle, {"/time_s"});
    EXPECT_GT(cycle["time_s"].get<double>(), previous_time);
    previous_time = cycle["time_s"].get<double>();
  }
  EXPECT_GT(j["timing"]["solver_s"].get<double>(), 0.0);

  // With the exact discretization (the default since issue 13) the reference
  // flown open loop ends 0.26 m from the target in the nominal environment,
  // so guidance cannot beat it: its path margins (docs/guidance-details.md)
  // deliberately keep the flight off the limits the reference rides. Measured:
  // 80.1 m and 239.8 m of altitude (72.6 m and 238.9 m with the tracking cost
  // as epigraph cones, the same problem solved along another path); the
  // bounds are 2 % above.
  const nlohmann::json open = ParseOneObject(OpenLoopReference().run.out);
  ASSERT_TRUE(open.is_object());
  EXPECT_LT(open["miss_distance_m"].get<double>(), 1.0);
  EXPECT_LT(j["miss_distance_m"].get<double>(), 81.7);
  EXPECT_LT(std::abs(Final(j, "altitude_m") - 25000.0), 244.6);
}

// --- bad usage and bad input: exit 2, a message naming what is wrong, no file

class SimulateBadInput : public ::testing::Test {
 protected:
  // Runs `simulate MISSION --json --out OUT ARGS...` and expects exit 2, the
  // `mentions` on stderr and no file at all left in the scratch directory
  // apart from the mission variant.
  void ExpectRejected(const std::string& mission, const std::vector<std::string>& args,
                      std::initializer_list<std::string> mentions) {
    std::vector<std::string> all = {"simulate", mission, "--json", "--out", out_};
    all.insert(all.end(), args.begin(), args.end());
    const RunResult r = RunCorridor(all);
    ExpectBadInput(r, mentions);
    EXPECT_FALSE(fs::exists(out_)) << r;
    for (const std::string& entry : dir_.Entries()) {
      EXPECT_TRUE(entry.size() > 5 && entry.substr(entry.size() - 5) == ".yaml")
          << "left behind: " << entry << "\n"
          << r;
    }
  }

  // Writes the benchmark mission with `line` replaced and returns its path.
  std::string Variant(const std::string& name, const std::string& line,
                      const std::string& replacement) {
    const std::string path = dir_.File(name + ".yaml");
    WriteText(path, ReplaceLine(ReadText(MissionPath()), line, replacement));
    return path;
  }

  ScratchDir dir_;
  std::string out_ = dir_.File("out.h5");
};

TEST_F(SimulateBadInput, NonexistentMissionFile) {
  const std::string missing = dir_.File("no-such-mission.yaml");
  ExpectRejected(missing, {"--bank-deg", "30"}, {missing});
}

TEST_F(SimulateBadInput, MissionIsADirectory) {
  ExpectRejected(dir_.path().string(), {"--bank-deg", "30"}, {dir_.path().string()});
}

TEST_F(SimulateBadInput, MissingMissionArgument) {
  const RunResult r = RunCorridor({"simulate", "--bank-deg", "30", "--json", "--out", out_});
  ExpectBadInput(r, {"mission"});
  EXPECT_FALSE(fs::exists(out_));
}

TEST_F(SimulateBadInput, UnknownFlag) {
  ExpectRejected(MissionPath(), {"--bank-deg", "30", "--bank-rad", "1"}, {"--bank-rad"});
}

TEST_F(SimulateBadInput, BankAngleFlagProblems) {
  ExpectRejected(MissionPath(), {"--bank-deg", "200"}, {"--bank-deg"});     // out of range
  ExpectRejected(MissionPath(), {"--bank-deg", "thirty"}, {"--bank-deg"});  // not a number
  ExpectRejected(MissionPath(), {"--bank-deg", "inf"}, {"--bank-deg"});     // not finite
  ExpectRejected(MissionPath(), {"--bank-deg"}, {"--bank-deg"});            // no value
}

TEST_F(SimulateBadInput, BankAngleNeedsOpenLoop) {
  ExpectRejected(MissionPath(), {"--bank-deg", "30", "--guidance", "offline"}, {"--bank-deg"});
}

TEST_F(SimulateBadInput, MissionChangeNeedsOnlineGuidance) {
  ExpectRejected(MissionPath(), {"--bank-deg", "30", "--mission-change", "case1"},
                 {"--mission-change"});
}

TEST_F(SimulateBadInput, DispersionFileProblems) {
  const std::string missing = dir_.File("no-such-dispersions.yaml");
  ExpectRejected(MissionPath(), {"--bank-deg", "30", "--dispersion", missing}, {missing});
  const std::string broken = dir_.File("broken-dispersions.yaml");
  WriteText(broken, "dispersions: [unclosed\n");
  ExpectRejected(MissionPath(), {"--bank-deg", "30", "--dispersion", broken}, {broken});
}

TEST_F(SimulateBadInput, UnknownGuidanceMode) {
  ExpectRejected(MissionPath(), {"--bank-deg", "30", "--guidance", "magic"}, {"--guidance"});
}

TEST_F(SimulateBadInput, OutputDirectoryDoesNotExist) {
  const std::string nowhere = dir_.File("no-such-dir/flight.h5");
  const RunResult r = Simulate({"--bank-deg", "30", "--json", "--out", nowhere});
  ExpectBadInput(r, {"--out", "no-such-dir"});
  EXPECT_FALSE(fs::exists(dir_.File("no-such-dir")));
}

TEST_F(SimulateBadInput, OutputIsADirectory) {
  const RunResult r = Simulate({"--bank-deg", "30", "--json", "--out", dir_.path().string()});
  ExpectBadInput(r, {"--out"});
  EXPECT_TRUE(dir_.Entries().empty());
}

TEST_F(SimulateBadInput, ExistingOutputIsLeftUntouched) {
  WriteText(out_, "previous contents");
  const std::string mission = Variant("bad-speed", "  speed_m_s: 7450.0", "  speed_m_s: -7450.0");
  const RunResult r = RunCorridor({"simulate", mission, "--bank-deg", "30", "--out", out_});
  ExpectBadInput(r, {mission, "entry.speed_m_s"});
  EXPECT_EQ(ReadText(out_), "previous contents");
  EXPECT_EQ(dir_.Entries(), (std::vector<std::string>{"bad-speed.yaml", "out.h5"}));
}

// One malformed variant of configs/missions/rlv-entry.yaml.
struct MalformedMission {
  const char* name;         // test name and file stem
  const char* line;         // the line of the benchmark mission to replace
  const char* replacement;  // its replacement
  const char* field;        // what stderr must name
};

void PrintTo(const MalformedMission& m, std::ostream* os) { *os << m.name; }

class SimulateMalformedMission : public SimulateBadInput,
                                 public ::testing::WithParamInterface<MalformedMission> {};

TEST_P(SimulateMalformedMission, ExitsTwoNamingFileAndField) {
  const MalformedMission& m = GetParam();
  const std::string mission = Variant(m.name, m.line, m.replacement);
  ExpectRejected(mission, {"--bank-deg", "30"}, {mission, m.field});
}

INSTANTIATE_TEST_SUITE_P(
    Variants, SimulateMalformedMission,
    ::testing::Values(
        // unknown keys
        MalformedMission{"unknown_top_level_key", "flight_time_s: 1600.0",
                         "flight_time_s: 1600.0\nflight_time: 1600.0", "flight_time"},
        MalformedMission{"unknown_nested_key", "  mass_kg: 104305.0",
                         "  mass_kg: 104305.0\n  mass_lb: 229956.0", "vehicle.mass_lb"},
        MalformedMission{"misspelled_key", "  heading_deg: 90.0", "  heading: 90.0",
                         "target.heading"},
        // out-of-range values
        MalformedMission{"negative_speed", "  speed_m_s: 7450.0", "  speed_m_s: -7450.0",
                         "entry.speed_m_s"},
        MalformedMission{"latitude_beyond_pole", "  latitude_deg: 0.0", "  latitude_deg: 95.0",
                         "entry.latitude_deg"},
        MalformedMission{"zero_flight_time", "flight_time_s: 1600.0", "flight_time_s: 0.0",
                         "flight_time_s"},
        MalformedMission{"zero_mass", "  mass_kg: 104305.0", "  mass_kg: 0.0", "vehicle.mass_kg"},
        MalformedMission{"target_above_entry", "  altitude_m: 25000.0", "  altitude_m: 125000.0",
                         "target.altitude_m"},
        MalformedMission{"entry_bank_beyond_limit", "  bank_deg: 0.0", "  bank_deg: 90.0",
                         "entry.bank_deg"},
        MalformedMission{"nan_value", "  mass_kg: 104305.0", "  mass_kg: .nan", "vehicle.mass_kg"},
        // wrong types
        MalformedMission{"text_for_number", "flight_time_s: 1600.0", "flight_time_s: long",
                         "flight_time_s"},
        MalformedMission{"number_with_unit", "  dynamic_pressure_Pa: 18000.0",
                         "  dynamic_pressure_Pa: \"18 kPa\"", "limits.dynamic_pressure_Pa"},
        MalformedMission{"bool_for_number", "  mass_kg: 104305.0", "  mass_kg: true",
                         "vehicle.mass_kg"},
        MalformedMission{"scalar_for_list",
                         "  lift_coefficient: [-0.041065, 0.016292, 0.0002602]   # CL = c0 + c1 "
                         "alpha + c2 alpha^2 (alpha in deg)",
                         "  lift_coefficient: 0.3", "vehicle.lift_coefficient"},
        MalformedMission{"short_list",
                         "  drag_coefficient: [0.080505, -0.03026, 0.86495]      # CD = d0 + d1 "
                         "CL + d2 CL^2",
                         "  drag_coefficient: [0.080505, -0.03026]", "vehicle.drag_coefficient"},
        MalformedMission{"list_for_string", "name: rlv-entry", "name: [rlv, entry]", "name"},
        MalformedMission{"unknown_enum",
                         "  model: us76                   # us76 | exponential (then "
                         "density0_kg_m3 and scale_height_m)",
                         "  model: us62", "atmosphere.model"},
        MalformedMission{"fraction_for_integer", "  output_step_s: 1.0",
                         "  output_step_s: 1.0\n  max_steps: 2.5", "plant.max_steps"},
        // structure
        MalformedMission{"missing_key", "flight_time_s: 1600.0", "", "flight_time_s"},
        MalformedMission{"yaml_syntax", "  latitude_deg: 70.0", "  latitude_deg: [70.0", "YAML"}),
    [](const ::testing::TestParamInfo<MalformedMission>& param_info) {
      return param_info.param.name;
    });

// Every option the contract names for `simulate` (architecture.md).
TEST(SimulateCommand, HelpListsTheContractOptions) {
  const RunResult r = RunCorridor({"simulate", "--help"});
  ASSERT_EQ(r.exit_code, 0) << r;
  for (const char* option : {"--guidance", "--bank-deg", "--dispersion", "--mission-change",
                             "--seed", "--out", "--json"}) {
    EXPECT_NE(r.out.find(option), std::string::npos) << option << "\n" << r;
  }
}

// --- input checks that once were bugs ----------------------

// A key given twice in one mapping is malformed YAML; the loader keeps the
// first value and ignores the second without a word.
TEST_F(SimulateBadInput, DuplicateKey) {
  const std::string mission =
      Variant("duplicate", "  mass_kg: 104305.0", "  mass_kg: 104305.0\n  mass_kg: 50000.0");
  ExpectRejected(mission, {"--bank-deg", "30"}, {mission, "mass_kg"});
}

// `--bank-deg nan` passes the range check in cli/simulate_command.cc (NaN
// compares false) and reaches plant::BankCommand, whose ApiError becomes a
// run-time failure (exit 3) instead of bad usage (exit 2).
TEST_F(SimulateBadInput, NanBankAngle) {
  ExpectRejected(MissionPath(), {"--bank-deg", "nan"}, {"--bank-deg"});
}

// `--seed -1` and `--seed 18446744073709551616` (2^64) are both accepted and
// fly seed 2^64 - 1: the std::uint64_t option of cli/simulate_command.cc
// takes CLI11's strtoull-like conversion, which wraps negatives and
// saturates overflow instead of rejecting them.
TEST_F(SimulateBadInput, NegativeOrOverflowingSeed) {
  ExpectRejected(MissionPath(), {"--bank-deg", "0", "--dispersion", "table6_1", "--seed", "-1"},
                 {"--seed"});
  ExpectRejected(MissionPath(),
                 {"--bank-deg", "0", "--dispersion", "table6_1", "--seed", "18446744073709551616"},
                 {"--seed"});
}

// --- plug-in guidance from the mission's guidance block -----------------

// The mission with a `guidance:` block naming the example plug-in by a path
// relative to the mission file (a copy of the library beside it).
std::string WritePluginMission(const ScratchDir& dir, const std::string& library) {
  std::ifstream in(MissionPath());
  std::stringstream text;
  text << in.rdbuf() << "guidance:\n  mode: plugin\n  library: " << library
       << "\n  cycles: 40\n  settings: {final_bank_deg: 40}\n";
  const std::string path = dir.File("plugin-mission.yaml");
  std::ofstream(path) << text.str();
  return path;
}

TEST(SimulatePlugin, FliesThePluginOfTheMissionFile) {
  ScratchDir dir;
  fs::copy_file(fs::path(CORRIDOR_BINARY).parent_path() / "plugins" / "libcorridor_fnpeg.so",
                dir.File("libfnpeg.so"));
  const RunResult r = RunCorridor({"simulate", WritePluginMission(dir, "libfnpeg.so"), "--guidance",
                                   "plugin", "--dispersion", "case1", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r;
  const nlohmann::json j = ParseOneObject(r.out);
  EXPECT_EQ(j["guidance"], "plugin");
  EXPECT_EQ(j["trial_status"], "ok");
  EXPECT_EQ(j["cycles"].size(), 40u);
  // The predictor-corrector nulls the range error (measured: 0.5 km with 80
  // cycles).
  EXPECT_LT(j["miss_distance_m"].get<double>(), 10e3);
}

TEST(SimulatePlugin, AMissingLibraryIsBadInput) {
  ScratchDir dir;
  const RunResult r =
      RunCorridor({"simulate", WritePluginMission(dir, "libnone.so"), "--guidance", "plugin"});
  ExpectBadInput(r, {"guidance.library", "libnone.so"});
}

}  // namespace
}  // namespace corridor::cli::test
