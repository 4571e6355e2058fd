#include "reports/compare.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/common/error.h"
#include "tests/reports/reference_data.h"
#include "tests/reports/store_fixture.h"

namespace corridor::reports {
namespace {

using testing::FixtureOptions;
using testing::ReferenceData;
using testing::ScratchDir;
using testing::WriteFixtureStore;

void ExpectClose(double got, double expected, const std::string& what, double rel) {
  EXPECT_NEAR(got, expected, rel * std::abs(expected) + 1e-300) << what;
}

class CompareFixture : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new ScratchDir();
    FixtureOptions baseline;
    baseline.trajectories = false;
    WriteFixtureStore(*dir_ / "base.h5", baseline);
    FixtureOptions candidate;
    candidate.trials = "fixture_candidate.csv";
    candidate.trajectories = false;
    WriteFixtureStore(*dir_ / "cand.h5", candidate);
    base_ = new Store(ReadStore(*dir_ / "base.h5"));
    cand_ = new Store(ReadStore(*dir_ / "cand.h5"));
    ref_ = new ReferenceData("report_expected.csv");
  }
  static void TearDownTestSuite() {
    delete ref_;
    delete cand_;
    delete base_;
    delete dir_;
  }

  static void ExpectMatches(const Comparison& c, const std::string& name) {
    EXPECT_EQ(c.regressions, ref_->count(name, "regressions")) << name;
    ASSERT_EQ(c.rates.size(), 5u);
    for (const RateComparison& r : c.rates) {
      const std::string k = name + ":rate:" + r.name;
      const std::vector<double>& v = ref_->values(k, "counts_test_p");
      EXPECT_EQ(r.baseline_events, static_cast<std::uint64_t>(v[0])) << k;
      EXPECT_EQ(r.candidate_events, static_cast<std::uint64_t>(v[1])) << k;
      EXPECT_EQ(r.test, v[2] == 0.0 ? "two-proportion-z" : "fisher-exact") << k;
      ExpectClose(r.result.p_value, v[3], k + " p", 1e-7);
      ExpectClose(r.p_adjusted, ref_->scalar(k, "p_adjusted"), k + " p adjusted", 1e-7);
      EXPECT_EQ(r.regression, ref_->scalar(k, "regression") != 0.0) << k;
    }
    std::size_t gated = 0;
    for (const DistributionComparison& d : c.distributions) {
      if (d.metric.rfind("cycles/", 0) == 0) {
        EXPECT_EQ(d.mann_whitney.p_value, 1.0);
        EXPECT_FALSE(d.regression);
        continue;
      }
      const std::string k = name + ":metric:" + d.metric;
      ASSERT_TRUE(d.tested) << k;
      const std::vector<double>& mw = ref_->values(k, "mann_whitney");
      const std::vector<double>& ks = ref_->values(k, "ks");
      ExpectClose(d.mann_whitney.statistic, mw[0], k + " U", 1e-12);
      ExpectClose(d.mann_whitney.p_value, mw[1], k + " MW p", 1e-7);
      ExpectClose(d.ks.statistic, ks[0], k + " D", 1e-12);
      ExpectClose(d.ks.p_value, ks[1], k + " KS p", 1e-6);
      ExpectClose(d.probability_candidate_greater, ref_->scalar(k, "probability_candidate_greater"),
                  k, 1e-12);
      if (d.direction != Direction::kNone) {
        ++gated;
        ExpectClose(d.p_adjusted, ref_->scalar(k, "p_adjusted"), k + " p adjusted", 1e-7);
        EXPECT_EQ(d.regression, ref_->scalar(k, "regression") != 0.0) << k;
      } else {
        EXPECT_FALSE(d.regression) << k;
      }
    }
    EXPECT_EQ(gated, 11u);
  }

  static ScratchDir* dir_;
  static Store* base_;
  static Store* cand_;
  static ReferenceData* ref_;
};

ScratchDir* CompareFixture::dir_ = nullptr;
Store* CompareFixture::base_ = nullptr;
Store* CompareFixture::cand_ = nullptr;
ReferenceData* CompareFixture::ref_ = nullptr;

TEST_F(CompareFixture, LowerMarginsAreASignificantRegression) {
  const Comparison c = CompareStores(*base_, *cand_);
  ExpectMatches(c, "compare_regressed");
  EXPECT_GT(c.regressions, 0u);
  const nlohmann::json j = ComparisonJson(c);
  EXPECT_TRUE(j["regressed"].get<bool>());
  EXPECT_TRUE(j["rates"]["violation_heat_rate"]["regression"].get<bool>());
  EXPECT_TRUE(j["metrics"]["margin_heat_rate"]["regression"].get<bool>());
  EXPECT_EQ(j["metrics"]["margin_heat_rate"]["direction"], "higher-is-better");
  EXPECT_FALSE(j["metrics"]["margin_normal_load"]["regression"].get<bool>());
  EXPECT_NE(ComparisonText(c).find("REGRESSION"), std::string::npos);
}

TEST_F(CompareFixture, HigherMarginsAreAnImprovementNotARegression) {
  const Comparison c = CompareStores(*cand_, *base_);
  ExpectMatches(c, "compare_improved");
  EXPECT_EQ(c.regressions, 0u);
  bool improved = false;
  for (const DistributionComparison& d : c.distributions) {
    if (d.metric == "margin_heat_rate") improved = d.significant && !d.regression;
  }
  EXPECT_TRUE(improved);
}

TEST_F(CompareFixture, ACampaignEqualsItself) {
  const Comparison c = CompareStores(*base_, *base_);
  ExpectMatches(c, "compare_same");
  EXPECT_EQ(c.regressions, 0u);
  for (const DistributionComparison& d : c.distributions) EXPECT_EQ(d.ks.statistic, 0.0);
}

TEST_F(CompareFixture, RejectsBadAlpha) {
  EXPECT_THROW(CompareStores(*base_, *cand_, {.alpha = 0.0}), InputError);
  EXPECT_THROW(CompareStores(*base_, *cand_, {.alpha = 1.0}), InputError);
}

TEST(Compare, Directions) {
  EXPECT_EQ(RegressionDirection("margin_heat_rate"), Direction::kHigherIsBetter);
  EXPECT_EQ(RegressionDirection("miss_distance_m"), Direction::kHigherIsWorse);
  EXPECT_EQ(RegressionDirection("solver_time_max_s"), Direction::kHigherIsWorse);
  EXPECT_EQ(RegressionDirection("cycles/tracking_solve_s"), Direction::kHigherIsWorse);
  EXPECT_EQ(RegressionDirection("peak_heat_rate_W_m2"), Direction::kHigherIsWorse);
  EXPECT_EQ(RegressionDirection("final_speed_m_s"), Direction::kNone);
  EXPECT_EQ(RegressionDirection("wall_time_s"), Direction::kNone);
}

TEST(Compare, HolmAdjustment) {
  // Worked by hand: sorted 0.01, 0.02, 0.03, 0.5 with m = 4 give 0.04, 0.06,
  // max(0.06, 0.06) = 0.06, max(0.06, 0.5) = 0.5.
  const std::vector<double> adjusted = HolmAdjust({0.03, 0.5, 0.01, 0.02});
  ASSERT_EQ(adjusted.size(), 4u);
  EXPECT_NEAR(adjusted[0], 0.06, 1e-15);
  EXPECT_NEAR(adjusted[1], 0.5, 1e-15);
  EXPECT_NEAR(adjusted[2], 0.04, 1e-15);
  EXPECT_NEAR(adjusted[3], 0.06, 1e-15);
  EXPECT_EQ(HolmAdjust({0.9, 0.8}), (std::vector<double>{1.0, 1.0}));
  EXPECT_TRUE(HolmAdjust({}).empty());
}

TEST(Compare, CampaignDifferencesNameGuidanceMissionAndDispersions) {
  Store a;
  a.guidance = "offline";
  a.mission_yaml = "name: m  # comment\nlimits: {heat_rate_W_m2: 1.52e6}\n";
  a.config_yaml =
      "guidance:\n  mode: offline\ndispersions:\n  density: {distribution: uniform, min: -5, "
      "max: 5, unit: percent}\nseed: 1\n";
  Store b = a;
  b.mission_yaml = "name: m\nlimits:\n  heat_rate_W_m2: 1.52e6\n";  // same YAML, other layout
  b.config_yaml = a.config_yaml + "trials: 10\n";                   // seed/trials do not count
  EXPECT_TRUE(CampaignDifferences(a, b).empty());
  Store c = a;
  c.guidance = "online";
  c.mission_yaml = "name: m\nlimits: {heat_rate_W_m2: 1.4e6}\n";
  c.config_yaml =
      "guidance:\n  mode: online\ndispersions:\n  density: {distribution: uniform, min: -10, "
      "max: 10, unit: percent}\n";
  const std::vector<std::string> d = CampaignDifferences(a, c);
  ASSERT_EQ(d.size(), 3u);
  EXPECT_NE(d[0].find("guidance differs: baseline offline, candidate online"), std::string::npos);
  EXPECT_NE(d[1].find("mission differs"), std::string::npos);
  EXPECT_NE(d[2].find("dispersions differ"), std::string::npos);
  // Same mission text, another CSV table behind it.
  Store e = a, f = a;
  e.mission_files = {{"cl.csv", "mach\\alpha_deg, 0, 30\n0, 0.1, 0.9\n"}};
  f.mission_files = {{"cl.csv", "mach\\alpha_deg, 0, 30\n0, 0.1, 1.0\n"}};
  EXPECT_TRUE(CampaignDifferences(e, e).empty());
  const std::vector<std::string> g = CampaignDifferences(e, f);
  ASSERT_EQ(g.size(), 1u);
  EXPECT_NE(g[0].find("data files differ"), std::string::npos);
}

}  // namespace
}  // namespace corridor::reports
