// End-to-end tests of `corridor report`, `check` and `compare`: the built
// binary (CORRIDOR_BINARY) run on fixture stores, checking exit codes,
// outputs and that bad input writes nothing.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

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
  for (const char* id :
       {"margin_heat_rate", "margin_dynamic_pressure", "margin_normal_load", "footprint",
        "history_heat_rate", "history_dynamic_pressure", "history_normal_load", "altitude_speed",
        "solver_cycles", "solver_trials", "miss_distance"}) {
    EXPECT_NE(html.find(std::string("id=\"plot-") + id + "\""), std::string::npos) << id;
  }
  const std::regex svg("<svg[\\s>]");
  EXPECT_EQ(
      std::distance(std::sregex_iterator(html.begin(), html.end(), svg), std::sregex_iterator()),
      11);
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
  for (const char* id :
       {"margin_heat_rate", "footprint", "history_heat_rate", "altitude_speed", "solver_cycles"}) {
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
      std::distance(std::sregex_iterator(dom.begin(), dom.end(), svg), std::sregex_iterator()), 11);
}

}  // namespace
}  // namespace corridor::reports
