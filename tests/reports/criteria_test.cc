#include "reports/criteria.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>

#include "core/common/error.h"
#include "tests/reports/reference_data.h"
#include "tests/reports/store_fixture.h"

namespace corridor::reports {
namespace {

using testing::ReferenceData;
using testing::ScratchDir;
using testing::WriteFixtureStore;

InputError ParseError(const std::string& text) {
  try {
    ParseCriteria(text, "crit.yaml");
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError for:\n" << text;
  return InputError("", 0, "", "");
}

TEST(Criteria, ParsesBothKindsWithDefaults) {
  const Criteria c = ParseCriteria(R"(confidence: 0.9
criteria:
  - constraint: heat_rate
    probability_at_least: 0.9973
  - name: miss
    metric: miss_distance_m
    statistic: p99.865
    at_most: 5000
  - metric: solver_failures
    statistic: sum
    at_least: 0
    at_most: 0
)",
                                   "crit.yaml");
  ASSERT_EQ(c.items.size(), 3u);
  EXPECT_EQ(c.items[0].kind, Criterion::Kind::kProbability);
  EXPECT_EQ(c.items[0].confidence, 0.9);
  EXPECT_EQ(c.items[0].line, 3);
  EXPECT_EQ(c.items[0].name, "P(heat_rate held) >= 0.9973 at 90 % confidence");
  EXPECT_EQ(c.items[1].name, "miss");
  EXPECT_EQ(c.items[1].line, 5);
  EXPECT_EQ(*c.items[1].at_most, 5000.0);
  EXPECT_FALSE(c.items[1].at_least.has_value());
  EXPECT_EQ(c.items[2].name, "sum(solver_failures) in [0, 0]");
}

TEST(Criteria, BadFilesNameLineAndField) {
  InputError e = ParseError("criteria:\n  - metric: x\n    statistic: median\n    at_most: 1\n");
  EXPECT_EQ(e.source(), "crit.yaml");
  EXPECT_EQ(e.line(), 3);
  EXPECT_NE(e.field().find("statistic"), std::string::npos) << e.what();

  e = ParseError("criteria:\n  - metric: x\n    statistic: p101\n    at_most: 1\n");
  EXPECT_EQ(e.line(), 3);

  e = ParseError("criteria:\n  - metric: x\n    statistic: max\n");
  EXPECT_EQ(e.line(), 2);
  EXPECT_NE(std::string(e.what()).find("at_most"), std::string::npos);

  e = ParseError("criteria:\n  - constraint: heat\n    probability_at_least: 0.9\n");
  EXPECT_EQ(e.line(), 2);
  EXPECT_NE(e.field().find("constraint"), std::string::npos);

  e = ParseError("criteria:\n  - constraint: all\n    probability_at_least: 1.5\n");
  EXPECT_EQ(e.line(), 3);

  e = ParseError("criteria:\n  - constraint: all\n    probability_at_least: 0.9\n    atmost: 3\n");
  EXPECT_EQ(e.line(), 4);
  EXPECT_NE(e.field().find("atmost"), std::string::npos);

  e = ParseError("criteria:\n  - constraint: all\n    metric: x\n    at_most: 1\n");
  EXPECT_EQ(e.line(), 2);

  e = ParseError("criteria: []\n");
  e = ParseError("confidence: 1\ncriteria:\n  - metric: x\n    statistic: max\n    at_most: 1\n");
  EXPECT_EQ(e.line(), 1);
  e = ParseError(
      "criteria:\n  - {name: a, metric: x, statistic: max, at_most: 1}\n"
      "  - {name: a, metric: y, statistic: max, at_most: 1}\n");
  EXPECT_EQ(e.line(), 3);
  e = ParseError("criteria:\n  - metric: x\n    statistic: max\n    at_most: 1\n    at_least: 2\n");
  EXPECT_EQ(e.line(), 5);
}

class CriteriaOnFixture : public ::testing::Test {
 protected:
  void SetUp() override {
    WriteFixtureStore(dir_ / "c.h5");
    store_ = ReadStore(dir_ / "c.h5");
  }
  ScratchDir dir_;
  Store store_;
  ReferenceData ref_{"report_expected.csv"};
};

TEST_F(CriteriaOnFixture, MeasuredValuesMatchTheIndependentComputation) {
  const Criteria c = ParseCriteria(R"(criteria:
  - constraint: heat_rate
    probability_at_least: 0.8
  - constraint: all
    probability_at_least: 0.9973
  - metric: miss_distance_m
    statistic: p99.865
    at_most: 1.0e9
  - metric: solver_failures
    statistic: sum
    at_most: 0
  - metric: status
    statistic: nonzero
    at_most: 0
  - metric: cycles/tracking_solve_s
    statistic: p99
    at_most: 1.0
  - metric: inputs/density
    statistic: mean
    at_least: 0.9
    at_most: 1.1
  - metric: margin_normal_load
    statistic: min
    at_least: 0
  - metric: solver_time_max_s
    statistic: std
    at_most: 1
  - metric: trial_index
    statistic: count
    at_least: 400
)",
                                   "crit.yaml");
  const std::vector<CriterionResult> r = EvaluateCriteria(c, store_);
  ASSERT_EQ(r.size(), 10u);
  EXPECT_NEAR(r[0].measured, ref_.scalar("constraint:heat_rate", "lower_one_sided"), 1e-10);
  EXPECT_TRUE(r[0].passed);
  EXPECT_NEAR(r[1].measured, ref_.scalar("constraint:all", "lower_one_sided"), 1e-10);
  EXPECT_FALSE(r[1].passed);
  EXPECT_NEAR(r[2].measured, ref_.values("metric:miss_distance_m", "percentiles")[5], 1e-6);
  EXPECT_TRUE(r[2].passed);
  EXPECT_EQ(r[3].measured, ref_.scalar("metric:solver_failures", "sum"));
  EXPECT_FALSE(r[3].passed);
  EXPECT_EQ(r[4].measured, 7.0);
  EXPECT_FALSE(r[4].passed);
  EXPECT_NEAR(r[5].measured, ref_.values("cycles:tracking_solve_s", "percentiles")[4], 1e-15);
  EXPECT_TRUE(r[5].passed);
  EXPECT_NEAR(r[6].measured, ref_.scalar("input:density", "mean"), 1e-12);
  EXPECT_TRUE(r[6].passed);
  EXPECT_EQ(r[7].measured, ref_.scalar("metric:margin_normal_load", "min"));
  EXPECT_FALSE(r[7].passed);
  EXPECT_NEAR(r[8].measured, ref_.scalar("metric:solver_time_max_s", "std"), 1e-12);
  EXPECT_EQ(r[9].measured, 400.0);
  EXPECT_TRUE(r[9].passed);
  EXPECT_NE(r[0].bound.find("one-sided Clopper-Pearson"), std::string::npos);
}

TEST_F(CriteriaOnFixture, UnknownMetricIsAnInputErrorAtItsLine) {
  const Criteria c = ParseCriteria(
      "criteria:\n  - metric: margin_heat_rate\n    statistic: min\n    at_least: -1\n"
      "  - metric: cycles/nope\n    statistic: max\n    at_most: 1\n",
      "crit.yaml");
  try {
    EvaluateCriteria(c, store_);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "crit.yaml");
    EXPECT_EQ(e.line(), 5);
    EXPECT_EQ(e.field(), "metric");
  }
}

TEST_F(CriteriaOnFixture, JunitHasOneTestcasePerCriterionWithMeasuredAndBound) {
  const Criteria c = ParseCriteria(
      "criteria:\n  - name: ok <one>\n    metric: trial_index\n    statistic: count\n    "
      "at_least: 1\n  - name: bad & failing\n    metric: status\n    statistic: nonzero\n"
      "    at_most: 0\n",
      "configs/criteria/smoke.yaml");
  const std::vector<CriterionResult> r = EvaluateCriteria(c, store_);
  std::ostringstream out;
  WriteJunit(out, c, store_, r, 0.25);
  const std::string xml = out.str();
  EXPECT_EQ(xml.rfind("<?xml", 0), 0u);
  EXPECT_NE(xml.find("<testsuite name=\"smoke\" tests=\"2\" failures=\"1\""), std::string::npos)
      << xml;
  EXPECT_NE(xml.find("<testcase name=\"ok &lt;one&gt;\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("<testcase name=\"bad &amp; failing\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("<property name=\"measured\" value=\"7\"/>"), std::string::npos) << xml;
  EXPECT_NE(xml.find("<property name=\"bound\" value=\"&lt;= 0\"/>"), std::string::npos) << xml;
  EXPECT_NE(xml.find("<failure type=\"criterion\" message=\"nonzero of status: measured 7, "
                     "expected &lt;= 0\""),
            std::string::npos)
      << xml;
  std::size_t failures = 0;
  for (std::size_t p = xml.find("<failure"); p != std::string::npos;
       p = xml.find("<failure", p + 1)) {
    ++failures;
  }
  EXPECT_EQ(failures, 1u);
}

TEST(Criteria, ShippedExamplesParse) {
  for (const char* name : {"nightly.yaml", "release.yaml", "smoke.yaml"}) {
    const std::string path = std::string(CORRIDOR_SOURCE_DIR) + "/configs/criteria/" + name;
    EXPECT_NO_THROW(LoadCriteria(path)) << path;
  }
}

}  // namespace
}  // namespace corridor::reports
