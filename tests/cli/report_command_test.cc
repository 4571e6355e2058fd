// Tests of cli/report_command.cc through the `corridor` binary: the three
// files of a report of a 12-trial open-loop store, and its confidence
// figures against their closed forms. Every trial holds the dynamic-pressure
// limit, so the Clopper-Pearson bounds of 12 successes in 12 are
// lower = (alpha / 2)^(1/12) two-sided, alpha^(1/12) one-sided, and the
// trials a clean demonstration of p at confidence 1 - alpha needs are
// ceil(ln alpha / ln p).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "tests/cli/cli_test_util.h"

namespace corridor::cli::test {
namespace {

TEST(ReportCommand, WritesTheReportWithClosedFormConfidenceBounds) {
  ScratchDir dir;
  WriteText(dir.File("m.yaml"),
            ReplaceLine(ReadText(MissionPath()), "  output_step_s: 1.0", "  output_step_s: 20.0"));
  WriteText(dir.File("c.yaml"),
            "mission: m.yaml\nguidance: {mode: open-loop, bank_deg: 20}\ntrials: 12\nseed: 7\n"
            "dispersions:\n  sampling: pseudo_random\n"
            "  density: {distribution: uniform, min: -5, max: 5, unit: percent}\n"
            "retention: none\n");
  const std::string store = dir.File("s.h5");
  ASSERT_EQ(RunCorridor({"run", dir.File("c.yaml"), "--out", store, "--quiet"}).exit_code, 0);
  const std::string out = dir.File("report");
  const RunResult r = RunCorridor({"report", store, "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r;
  for (const char* f : {"report.html", "report.json", "trials.csv"})
    EXPECT_TRUE(fs::exists(fs::path(out) / f)) << f;
  const std::string csv = ReadText(out + "/trials.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 13);  // header + 12 trials

  const nlohmann::json j = nlohmann::json::parse(ReadText(out + "/report.json"));
  EXPECT_EQ(j.at("trials"), 12);
  const nlohmann::json& q = j.at("constraints").at("dynamic_pressure");
  ASSERT_EQ(q.at("held"), 12);
  EXPECT_NEAR(q.at("lower").get<double>(), std::pow(0.025, 1.0 / 12.0), 1e-9);
  EXPECT_DOUBLE_EQ(q.at("upper").get<double>(), 1.0);
  const nlohmann::json& demo = q.at("demonstration");
  EXPECT_NEAR(demo.at("lower_one_sided").get<double>(), std::pow(0.05, 1.0 / 12.0), 1e-9);
  EXPECT_EQ(demo.at("trials_needed_no_failures").get<int>(),
            static_cast<int>(std::ceil(std::log(0.05) / std::log(0.9973))));
  EXPECT_FALSE(demo.at("demonstrated").get<bool>());
  // --json prints the same report.json on stdout and nothing else.
  const RunResult printed = RunCorridor({"report", store, "--json"});
  ASSERT_EQ(printed.exit_code, 0) << printed;
  EXPECT_EQ(ParseOneObject(printed.out).at("constraints"), j.at("constraints"));
}

}  // namespace
}  // namespace corridor::cli::test
