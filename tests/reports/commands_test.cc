// End-to-end tests of `corridor report`, `check` and `compare`: the built
// binary (CORRIDOR_BINARY) run on fixture stores, checking exit codes,
// outputs and that bad input writes nothing.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <optional>
#include <regex>
#include <sstream>
#include <string>

#include "reports/store_reader.h"
#include "tests/reports/store_fixture.h"

namespace corridor::reports {
namespace {

namespace fs = std::filesystem;
using testing::FixtureOptions;
using testing::Quote;
using testing::RunCommand;
using testing::ScratchDir;
using testing::WriteFixtureStore;

std::string Corridor(const std::string& args) {
  return Quote(CORRIDOR_BINARY) + " " + args + " 2>/dev/null";
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Every plot the fixture store allows (its trajectories have no longitude
// and latitude, so there is no ground track).
constexpr const char* kPlotIds[] = {"margin_heat_rate",
                                    "margin_dynamic_pressure",
                                    "margin_normal_load",
                                    "footprint",
                                    "history_heat_rate",
                                    "history_dynamic_pressure",
                                    "history_normal_load",
                                    "altitude_speed",
                                    "altitude_time",
                                    "convergence_probability",
                                    "convergence_percentiles",
                                    "scatter_margin_heat_rate",
                                    "scatter_margin_dynamic_pressure",
                                    "scatter_margin_normal_load",
                                    "scatter_miss_distance_m",
                                    "solver_cycles",
                                    "solver_trials",
                                    "miss_distance"};

class Commands : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new ScratchDir();
    WriteFixtureStore(*dir_ / "base.h5");
    FixtureOptions candidate;
    candidate.trials = "fixture_candidate.csv";
    candidate.trajectories = false;
    WriteFixtureStore(*dir_ / "cand.h5", candidate);
    FixtureOptions broken;
    broken.drop_columns = {"margin_normal_load"};
    WriteFixtureStore(*dir_ / "broken.h5", broken);
    std::ofstream(*dir_ / "pass.yaml") << "criteria:\n"
                                          "  - constraint: heat_rate\n"
                                          "    probability_at_least: 0.8\n"
                                          "  - metric: miss_distance_m\n"
                                          "    statistic: p99.865\n"
                                          "    at_most: 100000\n";
    std::ofstream(*dir_ / "fail.yaml") << "criteria:\n"
                                          "  - constraint: heat_rate\n"
                                          "    probability_at_least: 0.9973\n"
                                          "  - metric: miss_distance_m\n"
                                          "    statistic: p99.865\n"
                                          "    at_most: 100000\n";
    std::ofstream(*dir_ / "bad.yaml") << "criteria:\n  - metric: x\n    statistc: max\n";
  }
  static void TearDownTestSuite() { delete dir_; }
  static ScratchDir* dir_;
};

ScratchDir* Commands::dir_ = nullptr;

TEST_F(Commands, ReportJsonPrintsOnlyTheJsonObject) {
  const auto r = RunCommand(Corridor("report " + Quote(*dir_ / "base.h5") + " --json"));
  ASSERT_EQ(r.exit_code, 0);
  const nlohmann::json j = nlohmann::json::parse(r.out);  // throws if anything else is there
  EXPECT_EQ(j["trials"], 400);
  EXPECT_EQ(j["constraints"]["heat_rate"]["held"], 347);
  EXPECT_EQ(j["confidence"], 0.95);
}

TEST_F(Commands, ReportConfidenceFlag) {
  const auto r =
      RunCommand(Corridor("report " + Quote(*dir_ / "base.h5") + " --json --confidence 0.99"));
  ASSERT_EQ(r.exit_code, 0);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["confidence"], 0.99);
  EXPECT_EQ(
      RunCommand(Corridor("report " + Quote(*dir_ / "base.h5") + " --confidence 1.5")).exit_code,
      2);
}

TEST_F(Commands, ReportOutWritesHtmlJsonAndCsv) {
  const std::string out = *dir_ / "report-out";
  const auto r =
      RunCommand(Corridor("report " + Quote(*dir_ / "base.h5") + " --out " + Quote(out)));
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_TRUE(fs::exists(out + "/report.html"));
  EXPECT_TRUE(fs::exists(out + "/trials.csv"));
  const nlohmann::json j = nlohmann::json::parse(ReadFile(out + "/report.json"));
  EXPECT_EQ(j["trials"], 400);
  // No temporary files are left behind.
  std::size_t files = 0;
  for (const auto& entry : fs::directory_iterator(out)) {
    EXPECT_NE(entry.path().filename().string()[0], '.') << entry.path();
    ++files;
  }
  EXPECT_EQ(files, 3u);
  const std::string html = ReadFile(out + "/report.html");
  EXPECT_NE(html.find("Constraint satisfaction"), std::string::npos);
  EXPECT_NE(html.find("corridor rerun"), std::string::npos);
  // Self-contained: no external script, stylesheet or image.
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("src=\"http"), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  if (RunCommand("command -v gnuplot >/dev/null").exit_code != 0) {
    GTEST_SKIP() << "gnuplot is not installed: the page has no plots";
  }
  for (const char* id : kPlotIds) {
    EXPECT_NE(html.find(std::string("id=\"plot-") + id + "\""), std::string::npos) << id;
  }
  const std::regex svg("<svg[\\s>]");
  EXPECT_EQ(
      std::distance(std::sregex_iterator(html.begin(), html.end(), svg), std::sregex_iterator()),
      std::ssize(kPlotIds));
}

TEST_F(Commands, ReportOnBadInputExitsTwoAndWritesNothing) {
  const std::string out = *dir_ / "never";
  EXPECT_EQ(RunCommand(Corridor("report " + Quote(*dir_ / "broken.h5") + " --out " + Quote(out)))
                .exit_code,
            2);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(RunCommand(Corridor("report " + Quote(*dir_ / "absent.h5") + " --out " + Quote(out)))
                .exit_code,
            2);
  EXPECT_EQ(RunCommand(Corridor("report " + Quote(*dir_ / "pass.yaml") + " --out " + Quote(out)))
                .exit_code,
            2);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(RunCommand(Corridor("report " + Quote(*dir_ / "base.h5") + " --out " +
                                Quote(*dir_ / "no/such/dir")))
                .exit_code,
            2);
  EXPECT_EQ(RunCommand(Corridor("report " + Quote(*dir_ / "base.h5") + " --bogus")).exit_code, 2);
}

TEST_F(Commands, CheckExitCodesAndJunit) {
  const std::string base = Quote(*dir_ / "base.h5");
  const std::string junit = *dir_ / "check.xml";
  auto r = RunCommand(Corridor("check " + base + " --criteria " + Quote(*dir_ / "pass.yaml") +
                               " --junit " + Quote(junit)));
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(ReadFile(junit).find("failures=\"0\""), std::string::npos);

  r = RunCommand(Corridor("check " + base + " --criteria " + Quote(*dir_ / "fail.yaml") +
                          " --junit " + Quote(junit)));
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_NE(r.out.find("FAIL"), std::string::npos);
  const std::string xml = ReadFile(junit);
  EXPECT_NE(xml.find("tests=\"2\" failures=\"1\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("<testcase"), std::string::npos);

  // Bad criteria, missing store, store missing a column: exit 2, no JUnit.
  const std::string none = *dir_ / "none.xml";
  EXPECT_EQ(RunCommand(Corridor("check " + base + " --criteria " + Quote(*dir_ / "bad.yaml") +
                                " --junit " + Quote(none)))
                .exit_code,
            2);
  EXPECT_EQ(RunCommand(Corridor("check " + Quote(*dir_ / "absent.h5") + " --criteria " +
                                Quote(*dir_ / "pass.yaml") + " --junit " + Quote(none)))
                .exit_code,
            2);
  EXPECT_EQ(RunCommand(Corridor("check " + Quote(*dir_ / "broken.h5") + " --criteria " +
                                Quote(*dir_ / "pass.yaml") + " --junit " + Quote(none)))
                .exit_code,
            2);
  EXPECT_EQ(RunCommand(Corridor("check " + base)).exit_code, 2);  // --criteria is required
  EXPECT_FALSE(fs::exists(none));
}

TEST_F(Commands, NightlyCriteriaRunOnAStore) {
  const auto r = RunCommand(
      Corridor("check " + Quote(*dir_ / "base.h5") + " --criteria " +
               Quote(std::string(CORRIDOR_SOURCE_DIR) + "/configs/criteria/nightly.yaml")));
  // The fixture violates the heat-rate corridor in 13 % of its trials.
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_NE(r.out.find("FAIL  heat-rate corridor"), std::string::npos) << r.out;
}

TEST_F(Commands, CompareExitCodes) {
  const std::string base = Quote(*dir_ / "base.h5");
  const std::string cand = Quote(*dir_ / "cand.h5");
  auto r = RunCommand(Corridor("compare " + base + " " + cand + " --json"));
  EXPECT_EQ(r.exit_code, 1);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["regressed"].get<bool>());
  r = RunCommand(Corridor("compare " + cand + " " + base));
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("no significant regression"), std::string::npos);
  EXPECT_EQ(RunCommand(Corridor("compare " + base + " " + base)).exit_code, 0);
  EXPECT_EQ(RunCommand(Corridor("compare " + base + " " + Quote(*dir_ / "broken.h5"))).exit_code,
            2);
  EXPECT_EQ(RunCommand(Corridor("compare " + base + " " + cand + " --alpha 2")).exit_code, 2);
  EXPECT_EQ(RunCommand(Corridor("compare " + base)).exit_code, 2);
}

TEST_F(Commands, IndependentH5pyComputationAgrees) {
  const std::string script = std::string(CORRIDOR_SOURCE_DIR) + "/scripts/reports/verify_report.py";
  if (RunCommand("/usr/bin/python3 -c 'import h5py, numpy, scipy' >/dev/null 2>&1").exit_code !=
      0) {
    GTEST_SKIP() << "/usr/bin/python3 with h5py, numpy and scipy is not available";
  }
  const std::string json = *dir_ / "verify.json";
  ASSERT_EQ(RunCommand(Corridor("report " + Quote(*dir_ / "base.h5") + " --json > " + Quote(json)))
                .exit_code,
            0);
  const auto r = RunCommand("/usr/bin/python3 " + Quote(script) + " " + Quote(*dir_ / "base.h5") +
                            " " + Quote(json));
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("verify_report: agree"), std::string::npos) << r.out;
}

// A store of a vehicle from tables carries copies of its CSV files, so the
// report draws the corridor boundaries (which need the vehicle's aero) after
// the tables are gone; without the copies it says it cannot.
TEST_F(Commands, ATableVehicleStoreReportsItsCorridorBoundariesWithoutItsTables) {
  const ScratchDir dir;
  const std::string src = std::string(CORRIDOR_SOURCE_DIR) + "/configs/";
  fs::create_directories(fs::path(dir / "missions"));
  fs::create_directories(fs::path(dir / "vehicles/rlv"));
  for (const char* f : {"alpha.csv", "cl.csv", "cd.csv"}) {
    fs::copy_file(src + "vehicles/rlv/" + f, dir / (std::string("vehicles/rlv/") + f));
  }
  fs::copy_file(src + "missions/rlv-entry-tables.yaml", dir / "missions/m.yaml");
  std::ofstream(dir / "t.yaml") << "mission: missions/m.yaml\n"
                                << "guidance: {mode: open-loop, bank_deg: 40}\n"
                                << "trials: 2\nseed: 1\n"
                                << "dispersions:\n"
                                << "  density: {distribution: uniform, min: -5, max: 5, unit: "
                                   "percent}\n"
                                << "retention: all\n";
  ASSERT_EQ(RunCommand(Corridor("run " + Quote(dir / "t.yaml") + " --out " + Quote(dir / "t.h5") +
                                " --threads 1 --quiet"))
                .exit_code,
            0);
  EXPECT_EQ(ReadStore(dir / "t.h5").mission_files.size(), 3u);
  fs::remove_all(fs::path(dir / "vehicles"));
  const std::string report = Quote(CORRIDOR_BINARY) + " report " + Quote(dir / "t.h5") + " --out " +
                             Quote(dir / "rep") + " 2>&1";
  const auto with = RunCommand(report);
  EXPECT_EQ(with.exit_code, 0) << with.out;
  EXPECT_EQ(with.out.find("corridor boundaries not drawn"), std::string::npos) << with.out;
  if (RunCommand("/usr/bin/python3 -c 'import h5py' >/dev/null 2>&1").exit_code != 0) {
    GTEST_SKIP() << "/usr/bin/python3 with h5py is not available";
  }
  ASSERT_EQ(RunCommand("/usr/bin/python3 -c \"import h5py; f = h5py.File('" + dir / "t.h5" +
                       "', 'a'); del f['mission_files']\"")
                .exit_code,
            0);
  fs::remove_all(fs::path(dir / "rep"));
  const auto without = RunCommand(report);
  EXPECT_EQ(without.exit_code, 0) << without.out;
  EXPECT_NE(without.out.find("corridor boundaries not drawn"), std::string::npos) << without.out;
}

TEST_F(Commands, HtmlRendersInHeadlessChromiumWithItsPlots) {
  std::string browser;
  for (const char* name : {"chromium", "chromium-browser"}) {
    if (RunCommand(std::string("command -v ") + name + " >/dev/null 2>&1").exit_code == 0) {
      browser = name;
      break;
    }
  }
  if (browser.empty()) GTEST_SKIP() << "chromium is not installed";
  if (RunCommand("command -v gnuplot >/dev/null").exit_code != 0) {
    GTEST_SKIP() << "gnuplot is not installed: the page has no plots";
  }
  const std::string out = *dir_ / "chromium-out";
  ASSERT_EQ(
      RunCommand(Corridor("report " + Quote(*dir_ / "base.h5") + " --out " + Quote(out))).exit_code,
      0);
  const std::string profile = *dir_ / "chromium-profile";
  const std::string command =
      browser +
      " --headless --no-sandbox --disable-gpu --disable-background-networking "
      "--disable-component-update --disable-sync --no-first-run --disable-extensions "
      "--user-data-dir=" +
      Quote(profile) + " --dump-dom " + Quote("file://" + out + "/report.html") + " 2>/dev/null";
  const auto r = RunCommand("timeout 60 " + command);
  ASSERT_EQ(r.exit_code, 0) << "chromium failed";
  const std::string& dom = r.out;
  // The browser parsed the page into a DOM with every plot as an SVG element
  // holding drawn paths.
  EXPECT_NE(dom.find("<h1>Corridor campaign report</h1>"), std::string::npos);
  for (const char* id : kPlotIds) {
    const std::size_t at = dom.find(std::string("id=\"plot-") + id + "\"");
    ASSERT_NE(at, std::string::npos) << id;
    const std::size_t svg = dom.find("<svg", at);
    ASSERT_NE(svg, std::string::npos) << id;
    const std::size_t end = dom.find("</svg>", svg);
    ASSERT_NE(end, std::string::npos) << id;
    const std::string body = dom.substr(svg, end - svg);
    EXPECT_NE(body.find("<path"), std::string::npos) << id;
  }
  const std::regex svg("<svg[\\s>]");
  EXPECT_EQ(
      std::distance(std::sregex_iterator(dom.begin(), dom.end(), svg), std::sregex_iterator()),
      std::ssize(kPlotIds));
  // The review tables: footprint radii and normality, sensitivity,
  // filtering, worst trials by miss, unsupported percentiles.
  for (const char* text : {"CEP (50 %)", "Normality of the footprint (Mardia", "SRC / SRRC",
                           "Monte Carlo filtering", "(largest first)", "class=\"unsupported\"",
                           "Convergence with the trial count", "Entry corridor"}) {
    EXPECT_NE(dom.find(text), std::string::npos) << text;
  }
  // The same page printed to PDF by `corridor report --pdf`.
  const std::string pdf_out = *dir_ / "pdf-out";
  ASSERT_EQ(RunCommand("CORRIDOR_CHROMIUM=" + Quote(browser) + " " +
                       Corridor("report " + Quote(*dir_ / "base.h5") + " --out " + Quote(pdf_out) +
                                " --pdf"))
                .exit_code,
            0);
  const std::string pdf = ReadFile(pdf_out + "/report.pdf");
  EXPECT_EQ(pdf.substr(0, 5), "%PDF-");
  EXPECT_GT(pdf.size(), 10000u);
}

// Sequential stopping and the nightly job on small open-loop campaigns of
// the shipped mission, with limits moved so that the outcome is clear: every
// trial breaks the heat-rate limit ("broken"), or every trial holds every
// limit ("clean").
class Sequential : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new ScratchDir();
    const std::string source = CORRIDOR_SOURCE_DIR;
    const std::string mission = ReadFile(source + "/configs/missions/rlv-entry.yaml");
    auto variant = [&](const std::string& name, const std::string& heat, const std::string& q,
                       const std::string& n) {
      std::string text = std::regex_replace(mission, std::regex("heat_rate_W_m2: [0-9.e+]+"),
                                            "heat_rate_W_m2: " + heat);
      text = std::regex_replace(text, std::regex("dynamic_pressure_Pa: [0-9.e+]+"),
                                "dynamic_pressure_Pa: " + q);
      text =
          std::regex_replace(text, std::regex("normal_load_g: [0-9.e+]+"), "normal_load_g: " + n);
      std::ofstream(*dir_ / (name + "-mission.yaml")) << text;
      std::ofstream(*dir_ / (name + ".yaml"))
          << "name: " << name << "\nmission: " << name << "-mission.yaml\n"
          << "guidance:\n  mode: open-loop\n  bank_deg: 40.0\ntrials: 200\nseed: 7\n"
          << "dispersions:\n"
             "  initial_altitude_m: {distribution: uniform, min: -200, max: 200}\n"
             "  density: {distribution: uniform, min: -5, max: 5, unit: percent}\n"
             "  cl: {distribution: uniform, min: -5, max: 5, unit: percent}\n"
          << "retention: {every: 10}\n";
    };
    variant("broken", "1.0e5", "1.0e9", "100.0");
    variant("clean", "1.0e9", "1.0e9", "100.0");
    std::ofstream(*dir_ / "gate.yaml") << "confidence: 0.90\n"
                                          "criteria:\n"
                                          "  - constraint: all\n"
                                          "    probability_at_least: 0.90\n"
                                          "  - metric: status\n"
                                          "    statistic: nonzero\n"
                                          "    at_most: 0\n";
    std::ofstream(*dir_ / "strict.yaml") << "confidence: 0.90\n"
                                            "criteria:\n"
                                            "  - constraint: all\n"
                                            "    probability_at_least: 0.90\n"
                                            "  - metric: miss_distance_m\n"
                                            "    statistic: max\n"
                                            "    at_most: 1\n";
  }
  static void TearDownTestSuite() { delete dir_; }

  // Runs a campaign with --stop-when-decided gate.yaml; returns stdout and
  // the exit code.
  static testing::CommandResult Run(const std::string& name, const std::string& out, int trials) {
    return RunCommand(Corridor("run " + Quote(*dir_ / (name + ".yaml")) + " --out " +
                               Quote(*dir_ / out) + " --threads 1 --quiet --trials " +
                               std::to_string(trials) + " --stop-when-decided " +
                               Quote(*dir_ / "gate.yaml")));
  }
  static std::string Attribute(const std::string& store, const std::string& name) {
    return RunCommand("/usr/bin/python3 -c " +
                      Quote("import h5py,sys; v=h5py.File(sys.argv[1],'r').attrs[sys.argv[2]]; "
                            "print(v.decode() if isinstance(v, bytes) else v)") +
                      " " + Quote(*dir_ / store) + " " + name + " 2>/dev/null")
        .out;
  }
  static ScratchDir* dir_;
};

ScratchDir* Sequential::dir_ = nullptr;

bool HaveH5py() {
  return RunCommand("/usr/bin/python3 -c 'import h5py' 2>/dev/null").exit_code == 0;
}

TEST_F(Sequential, ABrokenLimitStopsTheCampaignAfterAFewTrials) {
  const auto r = Run("broken", "broken.h5", 200);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("gate decided: fails"), std::string::npos) << r.out;
  const Store store = ReadStore(*dir_ / "broken.h5");
  EXPECT_LT(store.trials(), 20u);
  EXPECT_EQ(store.complete, std::optional<bool>(false));
  if (!HaveH5py()) GTEST_SKIP() << "h5py is not installed: stop attributes not read";
  EXPECT_EQ(Attribute("broken.h5", "stop_decision"), "fails\n");
  EXPECT_LE(std::stoi(Attribute("broken.h5", "stop_decided_at_trials")), 5);
  EXPECT_NE(Attribute("broken.h5", "stop_rule").find("beta-binomial mixture"), std::string::npos);
}

TEST_F(Sequential, ACleanCampaignRunsUntilDemonstratedOrTheBudgetEnds) {
  // Every trial holds: the rule demonstrates P >= 0.9 at 90 % after 28
  // trials (the closed form of sequential.h); a budget of 10 ends first.
  const auto short_run = Run("clean", "clean-10.h5", 10);
  ASSERT_EQ(short_run.exit_code, 0) << short_run.out;
  EXPECT_NE(short_run.out.find("not decided"), std::string::npos) << short_run.out;
  const Store small = ReadStore(*dir_ / "clean-10.h5");
  EXPECT_EQ(small.trials(), 10u);
  EXPECT_EQ(small.complete, std::optional<bool>(true));
  const auto long_run = Run("clean", "clean-80.h5", 80);
  ASSERT_EQ(long_run.exit_code, 0) << long_run.out;
  EXPECT_NE(long_run.out.find("gate decided: holds after 28 trials"), std::string::npos)
      << long_run.out;
  const Store stopped = ReadStore(*dir_ / "clean-80.h5");
  EXPECT_GE(stopped.trials(), 28u);
  EXPECT_LT(stopped.trials(), 80u);
  if (!HaveH5py()) GTEST_SKIP() << "h5py is not installed: stop attributes not read";
  EXPECT_EQ(Attribute("clean-10.h5", "stop_decision"), "undecided\n");
  EXPECT_EQ(Attribute("clean-80.h5", "stop_decision"), "holds\n");
  EXPECT_EQ(Attribute("clean-80.h5", "stop_decided_at_trials"), "28\n");
}

TEST_F(Sequential, StopWhenDecidedRejectsStatisticOnlyCriteria) {
  std::ofstream(*dir_ / "stats-only.yaml")
      << "criteria:\n  - metric: miss_distance_m\n    statistic: max\n    at_most: 1\n";
  const std::string base = "run " + Quote(*dir_ / "clean.yaml") + " --quiet --out " +
                           Quote(*dir_ / "never.h5") + " --stop-when-decided ";
  EXPECT_EQ(RunCommand(Corridor(base + Quote(*dir_ / "stats-only.yaml"))).exit_code, 2);
  EXPECT_FALSE(fs::exists(*dir_ / "never.h5"));
}

// A resumed campaign replays the trials it already holds into the rule, so
// the rule decides at the same trial as one uninterrupted run: here a first
// run stops when P >= 0.90 is demonstrated (28 trials), and its resume under
// a stricter gate (P >= 0.95) must decide exactly where a fresh run under
// that gate does, not 28 trials later.
TEST_F(Sequential, AResumeReplaysTheStoredTrialsIntoTheRule) {
  std::ofstream(*dir_ / "gate95.yaml") << "confidence: 0.90\n"
                                          "criteria:\n"
                                          "  - constraint: all\n"
                                          "    probability_at_least: 0.95\n";
  auto run = [&](const std::string& out, const std::string& gate, bool resume) {
    return RunCommand(Corridor("run " + Quote(*dir_ / "clean.yaml") + " --out " +
                               Quote(*dir_ / out) + " --threads 1 --quiet --trials 120" +
                               (resume ? " --resume" : "") + " --stop-when-decided " +
                               Quote(*dir_ / gate)));
  };
  const auto fresh = run("fresh95.h5", "gate95.yaml", false);
  ASSERT_EQ(fresh.exit_code, 0) << fresh.out;
  const auto first = run("resumed95.h5", "gate.yaml", false);
  ASSERT_EQ(first.exit_code, 0) << first.out;
  EXPECT_NE(first.out.find("gate decided: holds after 28 trials"), std::string::npos) << first.out;
  const auto resumed = run("resumed95.h5", "gate95.yaml", true);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.out;
  const std::size_t at = fresh.out.find("gate decided: holds after ");
  ASSERT_NE(at, std::string::npos) << fresh.out;
  const std::string decided = fresh.out.substr(at, fresh.out.find(' ', at + 26) - at);
  EXPECT_NE(resumed.out.find(decided), std::string::npos)
      << "fresh: " << fresh.out << "\nresumed: " << resumed.out;
  // Both stores hold the trials up to the decision plus the few in flight
  // when it came (their number depends on timing); without the replay the
  // resumed store would hold 28 more (the test fails so when the replay is
  // skipped: measured 80 against 52).
  const double resumed_trials = static_cast<double>(ReadStore(*dir_ / "resumed95.h5").trials());
  const double fresh_trials = static_cast<double>(ReadStore(*dir_ / "fresh95.h5").trials());
  EXPECT_NEAR(resumed_trials, fresh_trials, 5.0);
}

TEST_F(Sequential, NightlyJobRunsChecksComparesReportsAndPromotes) {
  const std::string script = std::string(CORRIDOR_SOURCE_DIR) + "/scripts/nightly/nightly.sh";
  auto nightly = [&](const std::string& criteria, const std::string& out) {
    return RunCommand("bash " + Quote(script) + " --corridor " + Quote(CORRIDOR_BINARY) +
                      " --campaign " + Quote(*dir_ / "clean.yaml") + " --criteria " +
                      Quote(*dir_ / criteria) + " --baseline-dir " + Quote(*dir_ / "baseline") +
                      " --out " + Quote(*dir_ / out) + " --trials 60 --threads 1 2>&1");
  };
  // First night: no baseline yet; accepted and promoted.
  const auto first = nightly("gate.yaml", "night1");
  ASSERT_EQ(first.exit_code, 0) << first.out;
  EXPECT_NE(first.out.find("ACCEPTED"), std::string::npos);
  EXPECT_TRUE(fs::exists(*dir_ / "baseline/campaign.h5"));
  EXPECT_TRUE(fs::exists(*dir_ / "night1/junit.xml"));
  EXPECT_TRUE(fs::exists(*dir_ / "night1/report/report.html"));
  EXPECT_NE(ReadFile(*dir_ / "night1/junit.xml").find("<testsuite"), std::string::npos);
  // Second night: compared with the accepted baseline (the same campaign and
  // seed, so no regression) and promoted again.
  const auto second = nightly("gate.yaml", "night2");
  ASSERT_EQ(second.exit_code, 0) << second.out;
  const nlohmann::json compare = nlohmann::json::parse(ReadFile(*dir_ / "night2/compare.json"));
  EXPECT_EQ(compare["regressions"], 0);
  EXPECT_TRUE(compare["campaign_differences"].empty());
  const std::string accepted = ReadFile(*dir_ / "baseline/accepted.txt");
  EXPECT_NE(accepted.find("night2"), std::string::npos);
  // Third night: a criterion fails; rejected, and the baseline is kept.
  const auto third = nightly("strict.yaml", "night3");
  EXPECT_EQ(third.exit_code, 1) << third.out;
  EXPECT_NE(third.out.find("REJECTED"), std::string::npos);
  EXPECT_EQ(ReadFile(*dir_ / "baseline/accepted.txt"), accepted);
  EXPECT_NE(ReadFile(*dir_ / "night3/junit.xml").find("<failure"), std::string::npos);
  if (RunCommand("command -v chromium >/dev/null 2>&1").exit_code == 0) {
    EXPECT_GT(fs::file_size(*dir_ / "night1/report/report.pdf"), 1000u);
  }
}

// A small Saltelli-design campaign of the shipped mission, open loop (three
// inputs, N = 6: 30 trials), run by the binary: the store holds the design
// and each trial's coordinates, the stored inputs have the design's
// structure, and the report computes the indices.
TEST_F(Sequential, SaltelliCampaignStoresItsDesignAndReportsSobolIndices) {
  std::ofstream(*dir_ / "saltelli.yaml")
      << "name: saltelli\nmission: clean-mission.yaml\n"
      << "guidance:\n  mode: open-loop\n  bank_deg: 40.0\n"
      << "sensitivity_design: {method: saltelli, base_samples: 6}\nseed: 3\n"
      << "dispersions:\n"
         "  sampling: sobol\n"
         "  initial_altitude_m: {distribution: uniform, min: -200, max: 200}\n"
         "  density: {distribution: uniform, min: -5, max: 5, unit: percent}\n"
         "  cl: {distribution: uniform, min: -5, max: 5, unit: percent}\n"
      << "retention: none\n";
  const auto run = RunCommand(Corridor("run " + Quote(*dir_ / "saltelli.yaml") + " --out " +
                                       Quote(*dir_ / "saltelli.h5") + " --threads 1 --quiet"));
  ASSERT_EQ(run.exit_code, 0) << run.out;
  const Store store = ReadStore(*dir_ / "saltelli.h5");
  ASSERT_EQ(store.trials(), 30u);
  EXPECT_EQ(store.trials_planned, 30);
  EXPECT_EQ(store.sampling_design, "saltelli");
  EXPECT_EQ(store.design_base_samples, 6);
  const std::vector<std::string> inputs = {"cl", "density", "initial_altitude_m"};
  ASSERT_EQ(store.design_inputs, inputs);
  for (std::size_t r = 0; r < 30; ++r) {
    EXPECT_EQ(store.design_row[r], static_cast<std::int64_t>(r / 5));
    EXPECT_EQ(store.design_matrix[r], static_cast<std::int64_t>(r % 5));
  }
  for (std::size_t row = 0; row < 6; ++row) {
    for (std::size_t i = 0; i < 3; ++i) {
      for (std::size_t k = 0; k < 3; ++k) {
        const std::vector<double>& x = store.Find("inputs/" + inputs[k])->values;
        EXPECT_EQ(x[row * 5 + 2 + i], x[row * 5 + (k == i ? 1 : 0)])
            << "row " << row << " A_B^(" << i << ") " << inputs[k];
      }
    }
  }
  const auto report = RunCommand(Corridor("report " + Quote(*dir_ / "saltelli.h5") + " --json"));
  ASSERT_EQ(report.exit_code, 0);
  const nlohmann::json j = nlohmann::json::parse(report.out);
  ASSERT_FALSE(j["sobol"].is_null()) << j["sobol_note"];
  EXPECT_EQ(j["sobol"]["groups"], 6);
  EXPECT_EQ(j["sobol"]["groups_failed"], 0);
  const nlohmann::json& miss = j["sobol"]["outputs"]["miss_distance_m"];
  EXPECT_EQ(miss["groups_used"], 6);
  for (const std::string& input : inputs) {
    EXPECT_TRUE(miss["total"][input]["estimate"].is_number()) << input;
  }
  // A plain campaign has no design, and the report says so.
  ASSERT_EQ(RunCommand(Corridor("run " + Quote(*dir_ / "clean.yaml") + " --out " +
                                Quote(*dir_ / "plain-5.h5") + " --trials 5 --threads 1 --quiet"))
                .exit_code,
            0);
  const auto plain = RunCommand(Corridor("report " + Quote(*dir_ / "plain-5.h5") + " --json"));
  ASSERT_EQ(plain.exit_code, 0);
  const nlohmann::json p = nlohmann::json::parse(plain.out);
  EXPECT_TRUE(p["sobol"].is_null());
  EXPECT_NE(p["sobol_note"].get<std::string>().find("plain Monte Carlo"), std::string::npos);
}

// `trials` contradicting the design, and a Latin hypercube base, are
// refused before any file is written.
TEST_F(Sequential, SaltelliCampaignErrorsNameTheField) {
  const std::string base =
      "name: bad\nmission: clean-mission.yaml\nguidance:\n  mode: open-loop\n  bank_deg: 40\n"
      "seed: 3\nsensitivity_design: {method: saltelli, base_samples: 4}\n";
  std::ofstream(*dir_ / "bad-trials.yaml")
      << base
      << "trials: 10\ndispersions:\n  density: {distribution: uniform, min: -5, max: 5, "
         "unit: percent}\n";
  std::ofstream(*dir_ / "bad-lhs.yaml")
      << base
      << "dispersions:\n  sampling: latin_hypercube\n  density: {distribution: uniform, "
         "min: -5, max: 5, unit: percent}\n";
  for (const auto& [file, field] : {std::pair<std::string, std::string>{"bad-trials", "trials"},
                                    {"bad-lhs", "sensitivity_design"}}) {
    const auto r = RunCommand(Quote(CORRIDOR_BINARY) + " run " + Quote(*dir_ / (file + ".yaml")) +
                              " --out " + Quote(*dir_ / (file + ".h5")) + " 2>&1");
    EXPECT_EQ(r.exit_code, 2) << r.out;
    EXPECT_NE(r.out.find(field), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(*dir_ / (file + ".h5")));
  }
}

}  // namespace
}  // namespace corridor::reports
