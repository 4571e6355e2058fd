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
  const std::string store = dir.File("s.h5");
  ASSERT_EQ(RunOpenLoopCampaign(dir, "c.yaml", "20", 12, store).exit_code, 0);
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
