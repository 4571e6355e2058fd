// End-to-end tests of `corridor optimize` (cli/optimize_command.cc): the
// benchmark's maximum-final-speed problem solved by line-search SCP, its JSON
// summary (convergence, objective, one history entry per iteration, the
// propagated final state), the /trajectory and /propagated groups of --out,
// settings taken from the mission file, --export-socp subproblems solvable by
// `corridor socp`, and bad input exiting 2 with no output file.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/h5/h5.h"
#include "tests/cli/cli_test_util.h"

namespace corridor::cli::test {
namespace {

constexpr double kEarthRadius_m = 6378000.0;
constexpr double kGravity_m_s2 = 9.81;
constexpr double kFlightTime_s = 1600.0;
// Target of configs/missions/rlv-entry.yaml.
constexpr double kTargetAltitude_m = 25000.0;
constexpr double kTargetLongitude_deg = 12.0;
constexpr double kTargetLatitude_deg = 70.0;
constexpr double kTargetFlightPath_deg = -10.0;
constexpr double kTargetHeading_deg = 90.0;
// Limits of the mission.
constexpr double kHeatRateLimit_W_m2 = 1.52e6;
constexpr double kDynamicPressureLimit_Pa = 18000.0;
constexpr double kNormalLoadLimit_g = 2.5;
constexpr double kBankLimit_deg = 80.0;
constexpr double kBankRateLimit_deg_s = 10.0;
// The benchmark's maximum final speed (Wang 2018, section 5.6, with the
// 1520 kW/m^2 heat-rate limit).
constexpr double kMaxFinalSpeed_m_s = 947.7;

// The convergence tolerance of the line-search and trust-region algorithms
// (Wang 2018, Eq. 5.81: 200 m, 0.1 deg in the angles, 1 m/s, 1 deg in bank)
// and of the basic algorithm (the tolerance that Table 5.2's last iteration
// meets: 100 m, 0.05 deg, 1 m/s, 1 deg in bank), per state.
const std::map<std::string, double> kLineSearchTolerance = {
    {"altitude_m", 200.0},    {"longitude_deg", 0.1}, {"latitude_deg", 0.1}, {"speed_m_s", 1.0},
    {"flight_path_deg", 0.1}, {"heading_deg", 0.1},   {"bank_deg", 1.0}};
const std::map<std::string, double> kBasicTolerance = {
    {"altitude_m", 100.0},     {"longitude_deg", 0.05}, {"latitude_deg", 0.05}, {"speed_m_s", 1.0},
    {"flight_path_deg", 0.05}, {"heading_deg", 0.05},   {"bank_deg", 1.0}};

// Every state's change in `max_change` is within its tolerance.
void ExpectWithinTolerance(const nlohmann::json& max_change,
                           const std::map<std::string, double>& tolerance) {
  for (const auto& [state, tol] : tolerance) {
    ASSERT_TRUE(max_change.contains(state)) << state;
    EXPECT_LE(max_change[state].get<double>(), tol) << state;
  }
}

const std::vector<std::string>& StateNames() {
  static const std::vector<std::string> names = {"altitude_m", "longitude_deg",   "latitude_deg",
                                                 "speed_m_s",  "flight_path_deg", "heading_deg",
                                                 "bank_deg"};
  return names;
}

std::map<std::string, std::vector<double>> ReadTrajectoryGroup(const h5::File& file,
                                                               const std::string& group) {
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
    const std::string path = group + "/" + name;
    if (!file.IsDataset(path)) {
      ADD_FAILURE() << "missing dataset " << path;
      continue;
    }
    const h5::Dataset dataset = file.OpenDataset(path);
    EXPECT_EQ(dataset.Units(), units) << path;
    data[name] = dataset.Read<double>();
    EXPECT_EQ(data[name].size(), data.begin()->second.size()) << path;
  }
  return data;
}

double Max(const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); }
double MaxAbs(const std::vector<double>& v) {
  double m = 0.0;
  for (const double x : v) m = std::max(m, std::abs(x));
  return m;
}

// One line-search, maximum-final-speed optimization shared by the tests
// (about 1-3 s).
class OptimizeCommand : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = std::make_unique<ScratchDir>();
    out_ = dir_->File("optimized.h5");
    run_ = std::make_unique<RunResult>(
        RunCorridor({"optimize", MissionPath(), "--objective", "max-final-speed", "--algorithm",
                     "line-search", "--json", "--out", out_}));
  }
  static void TearDownTestSuite() {
    run_.reset();
    dir_.reset();
  }
  void SetUp() override {
    ASSERT_EQ(run_->exit_code, 0) << *run_;
    json_ = ParseOneObject(run_->out);
    ASSERT_TRUE(json_.is_object());
  }

  static std::unique_ptr<ScratchDir> dir_;
  static std::unique_ptr<RunResult> run_;
  static std::string out_;
  nlohmann::json json_;
};

std::unique_ptr<ScratchDir> OptimizeCommand::dir_;
std::unique_ptr<RunResult> OptimizeCommand::run_;
std::string OptimizeCommand::out_;

TEST_F(OptimizeCommand, ConvergesToTheBenchmarkMaximumFinalSpeed) {
  const nlohmann::json& j = json_;
  ASSERT_TRUE(j.contains("converged"));
  EXPECT_EQ(j["converged"], true);
  EXPECT_TRUE(j["status"].is_string());
  ASSERT_TRUE(j["iterations"].is_number_integer());
  EXPECT_GT(j["iterations"].get<int>(), 0);
  EXPECT_EQ(j["objective"]["name"], "max-final-speed");
  ExpectFiniteNumbers(j, {"/objective/value"});
  EXPECT_NEAR(j["objective"]["value"].get<double>(), kMaxFinalSpeed_m_s, 2.0);
}

TEST_F(OptimizeCommand, JsonHasTheFlightSummaryKeys) {
  ExpectFlightSummaryKeys(json_);
  EXPECT_GE(json_["timing"]["total_s"].get<double>(), json_["timing"]["solver_s"].get<double>());
  EXPECT_GT(json_["timing"]["solver_s"].get<double>(), 0.0);
}

TEST_F(OptimizeCommand, HistoryHasOneEntryPerIteration) {
  const nlohmann::json& history = json_["history"];
  ASSERT_TRUE(history.is_array());
  ASSERT_EQ(history.size(), json_["iterations"].get<std::size_t>());
  for (std::size_t k = 0; k < history.size(); ++k) {
    SCOPED_TRACE("history[" + std::to_string(k) + "]");
    const nlohmann::json& h = history[k];
    ASSERT_TRUE(h.is_object());
    EXPECT_EQ(h["iteration"], k + 1);
    ExpectFiniteNumbers(
        h, {"/objective", "/merit", "/step_length", "/solver_iterations", "/solver_time_s"});
    // Line search: a step in (0, 1].
    EXPECT_GT(h["step_length"].get<double>(), 0.0);
    EXPECT_LE(h["step_length"].get<double>(), 1.0);
    EXPECT_GT(h["solver_iterations"].get<int>(), 0);
    EXPECT_GE(h["solver_time_s"].get<double>(), 0.0);
    // The max change of each state, as in Table 5.2.
    ASSERT_TRUE(h["max_change"].is_object());
    for (const std::string& state : StateNames()) {
      ASSERT_TRUE(h["max_change"].contains(state)) << state;
      EXPECT_GE(h["max_change"][state].get<double>(), 0.0) << state;
    }
  }
  // The reported objective is the last iterate's.
  const double last = history.back()["objective"].get<double>();
  EXPECT_NEAR(json_["objective"]["value"].get<double>(), last, 1e-9 * std::abs(last));
  // Converged in the sense of Table 5.2: the last iteration changed every
  // state by no more than its tolerance.
  ExpectWithinTolerance(history.back()["max_change"], kLineSearchTolerance);
}

// "final" is the CVODE plant flying the optimal bank history: close to the
// target, not on it (the optimizer's discretization is coarser).
TEST_F(OptimizeCommand, PropagatedFinalStateIsNearTheTarget) {
  const nlohmann::json& f = json_["final"];
  EXPECT_DOUBLE_EQ(f["time_s"].get<double>(), kFlightTime_s);
  EXPECT_NEAR(f["altitude_m"].get<double>(), kTargetAltitude_m, 1000.0);
  EXPECT_NEAR(f["longitude_deg"].get<double>(), kTargetLongitude_deg, 0.1);
  EXPECT_NEAR(f["latitude_deg"].get<double>(), kTargetLatitude_deg, 0.1);
  EXPECT_NEAR(f["flight_path_deg"].get<double>(), kTargetFlightPath_deg, 1.0);
  EXPECT_NEAR(f["heading_deg"].get<double>(), kTargetHeading_deg, 2.0);
  EXPECT_NEAR(f["speed_m_s"].get<double>(), json_["objective"]["value"].get<double>(), 10.0);
  const double miss =
      GreatCircle_m(kEarthRadius_m, f["longitude_deg"].get<double>(),
                    f["latitude_deg"].get<double>(), kTargetLongitude_deg, kTargetLatitude_deg);
  EXPECT_NEAR(json_["miss_distance_m"].get<double>(), miss, 1e-6 * miss + 1e-3);
  EXPECT_LT(miss, 5000.0);
  // The plant's peaks sit at the limits the optimizer holds, within 2 %.
  EXPECT_LT(json_["peaks"]["heat_rate_W_m2"].get<double>(), 1.02 * kHeatRateLimit_W_m2);
  EXPECT_LT(json_["peaks"]["dynamic_pressure_Pa"].get<double>(), 1.02 * kDynamicPressureLimit_Pa);
  EXPECT_LT(json_["peaks"]["normal_load_g"].get<double>(), kNormalLoadLimit_g);
}

TEST_F(OptimizeCommand, OutWritesTheOptimizedAndPropagatedTrajectories) {
  EXPECT_EQ(dir_->Entries(), std::vector<std::string>{"optimized.h5"});
  const h5::File file = h5::File::Open(out_);

  // /trajectory: the optimizer's nodes, on the target and inside every limit.
  const auto opt = ReadTrajectoryGroup(file, "/trajectory");
  ASSERT_EQ(opt.size(), 12u);
  const std::vector<double>& t = opt.at("time_s");
  ASSERT_GE(t.size(), 2u);
  EXPECT_DOUBLE_EQ(t.front(), 0.0);
  EXPECT_NEAR(t.back(), kFlightTime_s, 1e-9);
  EXPECT_TRUE(std::is_sorted(t.begin(), t.end()));
  EXPECT_NEAR(opt.at("altitude_m").back(), kTargetAltitude_m, 1.0);
  EXPECT_NEAR(opt.at("longitude_deg").back(), kTargetLongitude_deg, 1e-6);
  EXPECT_NEAR(opt.at("latitude_deg").back(), kTargetLatitude_deg, 1e-6);
  EXPECT_NEAR(opt.at("flight_path_deg").back(), kTargetFlightPath_deg, 1e-6);
  EXPECT_NEAR(opt.at("heading_deg").back(), kTargetHeading_deg, 1e-6);
  const double value = json_["objective"]["value"].get<double>();
  EXPECT_NEAR(opt.at("speed_m_s").back(), value, 1e-6 * value);
  EXPECT_LE(Max(opt.at("heat_rate_W_m2")), kHeatRateLimit_W_m2 * (1.0 + 1e-4));
  EXPECT_LE(Max(opt.at("dynamic_pressure_Pa")), kDynamicPressureLimit_Pa * (1.0 + 1e-4));
  EXPECT_LE(Max(opt.at("normal_load_g")), kNormalLoadLimit_g * (1.0 + 1e-4));
  EXPECT_LE(MaxAbs(opt.at("bank_deg")), kBankLimit_deg + 1e-6);
  EXPECT_LE(MaxAbs(opt.at("bank_rate_deg_s")), kBankRateLimit_deg_s + 1e-6);
  // The heat-rate limit binds on the first pulse (the benchmark's point),
  // within 0.2 %: the max V(tf) objective does not pin the first pulse's
  // peak, and the converged iterate depends on the line search's path
  // (1518.3 kW/m^2 with both Goldstein conditions, 1520.0 with the
  // sufficient-decrease test alone; both 947.69 m/s).
  EXPECT_GT(Max(opt.at("heat_rate_W_m2")), kHeatRateLimit_W_m2 * (1.0 - 2e-3));

  // /propagated: the plant's flight, whose last sample is the JSON's final state.
  const auto prop = ReadTrajectoryGroup(file, "/propagated");
  ASSERT_EQ(prop.size(), 12u);
  ASSERT_FALSE(prop.at("time_s").empty());
  for (const std::string& key : FinalStateKeys()) {
    EXPECT_DOUBLE_EQ(prop.at(key).back(), json_["final"][key].get<double>()) << key;
  }
  EXPECT_LE(Max(prop.at("heat_rate_W_m2")), json_["peaks"]["heat_rate_W_m2"].get<double>());
}

// Objective, algorithm and nodes default to the mission's optimizer section
// (min-final-speed, basic); minimizing the final speed ends far slower than
// maximizing it. The exported subproblems solve with `corridor socp`.
TEST(OptimizeSettings, DefaultsFromTheMissionAndExportedSubproblems) {
  ScratchDir dir;
  const std::string exports = dir.File("socp");
  // The mission's own grid (N = 200): with the exact discretization, the
  // default since issue 13, basic SCP at N = 50 (32 s intervals) stops at
  // the iteration limit (30 iterations, measured); at N = 200 it converges.
  const RunResult r = RunCorridor({"optimize", MissionPath(), "--export-socp", exports, "--json"});
  ASSERT_EQ(r.exit_code, 0) << r;
  const nlohmann::json j = ParseOneObject(r.out);
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(j["converged"], true);
  EXPECT_EQ(j["objective"]["name"], "min-final-speed");
  EXPECT_EQ(j["algorithm"], "basic");
  EXPECT_EQ(j["nodes"], 200);
  const double value = j["objective"]["value"].get<double>();
  EXPECT_GT(value, 0.0);
  EXPECT_LT(value, kMaxFinalSpeed_m_s - 100.0);
  ASSERT_TRUE(j["history"].is_array());
  EXPECT_EQ(j["history"].size(), j["iterations"].get<std::size_t>());
  ExpectWithinTolerance(j["history"].back()["max_change"], kBasicTolerance);

  // One subproblem per iteration at least (widened retries add more).
  const int iterations = j["iterations"].get<int>();
  std::size_t files = 0;
  for (const fs::directory_entry& e : fs::directory_iterator(exports)) {
    EXPECT_EQ(e.path().extension(), ".cbf") << e.path();
    ++files;
  }
  EXPECT_GE(files, static_cast<std::size_t>(iterations));
  char name[32];
  std::snprintf(name, sizeof name, "iteration_%03d.cbf", iterations);
  const std::string last = (fs::path(exports) / name).string();
  ASSERT_TRUE(fs::exists(last)) << last;
  const RunResult s = RunCorridor({"socp", last, "--json"});
  ASSERT_EQ(s.exit_code, 0) << s;
  const nlohmann::json solve = ParseOneObject(s.out);
  ASSERT_TRUE(solve.is_object());
  EXPECT_EQ(solve["status"], "optimal");
  // The subproblem is posed in the seed's scaling (speed by sqrt(R0 g0)); at
  // convergence its objective is the final speed, up to small penalty terms.
  ASSERT_TRUE(solve["objective"].is_number());
  const double scaled =
      solve["objective"].get<double>() * std::sqrt(kEarthRadius_m * kGravity_m_s2);
  EXPECT_NEAR(scaled, value, 0.01 * value);
}

// --- bad usage and bad input: exit 2, nothing written ------------------------

class OptimizeBadInput : public ::testing::Test {
 protected:
  void ExpectRejected(const std::vector<std::string>& args,
                      std::initializer_list<std::string> mentions) {
    std::vector<std::string> all = {"optimize"};
    all.insert(all.end(), args.begin(), args.end());
    all.insert(all.end(), {"--json", "--out", out_});
    const RunResult r = RunCorridor(all);
    ExpectBadInput(r, mentions);
    EXPECT_FALSE(fs::exists(out_)) << r;
    for (const std::string& entry : dir_.Entries()) {
      EXPECT_TRUE(entry.size() > 5 && entry.substr(entry.size() - 5) == ".yaml")
          << "left behind: " << entry << "\n"
          << r;
    }
  }
  std::string Variant(const std::string& name, const std::string& line,
                      const std::string& replacement) {
    const std::string path = dir_.File(name + ".yaml");
    WriteText(path, ReplaceLine(ReadText(MissionPath()), line, replacement));
    return path;
  }

  ScratchDir dir_;
  std::string out_ = dir_.File("out.h5");
};

TEST_F(OptimizeBadInput, TooFewNodes) {
  ExpectRejected({MissionPath(), "--nodes", "2"}, {"--nodes"});
}

TEST_F(OptimizeBadInput, NodesOutOfRangeOrNotAnInteger) {
  ExpectRejected({MissionPath(), "--nodes", "100000"}, {"--nodes"});
  ExpectRejected({MissionPath(), "--nodes", "-5"}, {"--nodes"});
  ExpectRejected({MissionPath(), "--nodes", "many"}, {"--nodes"});
  ExpectRejected({MissionPath(), "--nodes", "50.5"}, {"--nodes"});
}

TEST_F(OptimizeBadInput, UnknownObjectiveOrAlgorithm) {
  ExpectRejected({MissionPath(), "--objective", "max-heat-load"}, {"--objective"});
  ExpectRejected({MissionPath(), "--algorithm", "newton"}, {"--algorithm"});
}

TEST_F(OptimizeBadInput, UnknownFlag) {
  ExpectRejected({MissionPath(), "--bank-deg", "30"}, {"--bank-deg"});
}

TEST_F(OptimizeBadInput, NonexistentMission) {
  const std::string missing = dir_.File("missing.yaml");
  ExpectRejected({missing}, {missing});
}

TEST_F(OptimizeBadInput, MalformedMission) {
  const std::string unknown =
      Variant("unknown", "  mass_kg: 104305.0", "  mass_kg: 104305.0\n  mass_lb: 229956.0");
  ExpectRejected({unknown}, {unknown, "vehicle.mass_lb"});
  const std::string range = Variant("range", "flight_time_s: 1600.0", "flight_time_s: -1.0");
  ExpectRejected({range}, {range, "flight_time_s"});
  const std::string type = Variant("type", "  mass_kg: 104305.0", "  mass_kg: heavy");
  ExpectRejected({type}, {type, "vehicle.mass_kg"});
}

TEST_F(OptimizeBadInput, MalformedOptimizerSection) {
  const std::string unknown =
      Variant("opt-unknown", "  max_iterations: 100", "  max_iterations: 100\n  max_iteration: 5");
  ExpectRejected({unknown}, {unknown, "optimizer.max_iteration"});
  const std::string nodes = Variant("opt-nodes",
                                    "  nodes: 200                    # N intervals "
                                    "(N + 1 nodes), 8 s steps",
                                    "  nodes: 2");
  ExpectRejected({nodes}, {nodes, "optimizer.nodes"});
  const std::string objective =
      Variant("opt-objective",
              "  objective: min-final-speed    # min-final-speed | max-final-speed | min-heat-load",
              "  objective: fastest");
  ExpectRejected({objective}, {objective, "optimizer.objective"});
  const std::string iterations =
      Variant("opt-iterations", "  max_iterations: 100", "  max_iterations: thirty");
  ExpectRejected({iterations}, {iterations, "optimizer.max_iterations"});
}

TEST_F(OptimizeBadInput, ExistingOutputIsLeftUntouched) {
  WriteText(out_, "previous contents");
  const RunResult r = RunCorridor({"optimize", MissionPath(), "--nodes", "2", "--out", out_});
  ExpectBadInput(r, {"--nodes"});
  EXPECT_EQ(ReadText(out_), "previous contents");
}

TEST_F(OptimizeBadInput, OutputDirectoryDoesNotExist) {
  const std::string nowhere = dir_.File("no-such-dir/optimized.h5");
  const RunResult r = RunCorridor({"optimize", MissionPath(), "--json", "--out", nowhere});
  ExpectBadInput(r, {"--out", "no-such-dir"});
  EXPECT_FALSE(fs::exists(dir_.File("no-such-dir")));
}

// --export-socp naming an existing regular file is bad usage, but
// std::filesystem::create_directories (core/scp/scp.cc) throws a
// filesystem_error that the command reports as a run-time failure (exit 3).
TEST_F(OptimizeBadInput, ExportDirectoryIsAFile) {
  const std::string file = dir_.File("not-a-dir.yaml");
  WriteText(file, "x\n");
  ExpectRejected({MissionPath(), "--export-socp", file}, {"--export-socp"});
}

}  // namespace
}  // namespace corridor::cli::test
