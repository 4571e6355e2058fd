#include "reports/confidence.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>

#include "core/common/error.h"
#include "tests/reports/reference_data.h"

namespace corridor::reports {
namespace {

using testing::ReferenceData;

// Relative agreement expected between Boost's and scipy's Beta quantiles.
void expect_close(double got, double expected, const std::string& what) {
  EXPECT_NEAR(got, expected, 1e-10 * std::abs(expected) + 1e-300) << what;
}

TEST(ClopperPearson, PublishedValues) {
  // x = 0 of n = 10 at 95 %: the classic upper limit 0.3085 (1 - 0.025^(1/10)).
  const Interval zero = ClopperPearson(0, 10);
  EXPECT_EQ(zero.lower, 0.0);
  EXPECT_NEAR(zero.upper, 0.3085, 5e-5);
  EXPECT_NEAR(zero.upper, 1.0 - std::pow(0.025, 0.1), 1e-14);
  // All n successes: the mirror image, lower = 0.025^(1/n), upper = 1.
  const Interval all = ClopperPearson(10, 10);
  EXPECT_NEAR(all.lower, std::pow(0.025, 0.1), 1e-14);
  EXPECT_EQ(all.upper, 1.0);
  // One-sided, zero failures: lower = (1 - c)^(1/n).
  EXPECT_NEAR(ClopperPearsonLower(1000, 1000, 0.95), std::pow(0.05, 1e-3), 1e-14);
  // 0 events in n trials, one-sided 95 % upper bound: about 3 / n (rule of three).
  EXPECT_NEAR(ClopperPearsonUpper(0, 1000, 0.95), 1.0 - std::pow(0.05, 1e-3), 1e-14);
  EXPECT_NEAR(ClopperPearsonUpper(0, 1000, 0.95) * 1000.0, 3.0, 0.01);
}

TEST(ClopperPearson, MatchesScipy) {
  const ReferenceData ref("binomial.csv");
  ASSERT_GT(ref.cases().size(), 150u);
  for (const std::string& name : ref.cases()) {
    const std::vector<double>& row = ref.values(name, "row");
    ASSERT_EQ(row.size(), 7u);
    const auto k = static_cast<std::uint64_t>(row[0]);
    const auto n = static_cast<std::uint64_t>(row[1]);
    const double c = row[2];
    const Interval two = ClopperPearson(k, n, c);
    expect_close(two.lower, row[3], name + " two-sided lower");
    expect_close(two.upper, row[4], name + " two-sided upper");
    expect_close(ClopperPearsonLower(k, n, c), row[5], name + " one-sided lower");
    expect_close(ClopperPearsonUpper(k, n, c), row[6], name + " one-sided upper");
  }
}

TEST(ClopperPearson, OneSidedAtCEqualsTwoSidedAt2CMinus1) {
  for (std::uint64_t k : {1u, 5u, 37u, 99u}) {
    EXPECT_NEAR(ClopperPearsonLower(k, 100, 0.95), ClopperPearson(k, 100, 0.90).lower, 1e-14);
    EXPECT_LT(ClopperPearson(k, 100, 0.95).lower, ClopperPearsonLower(k, 100, 0.95));
  }
}

TEST(ClopperPearson, RejectsMisuse) {
  EXPECT_THROW(ClopperPearson(0, 0), ApiError);
  EXPECT_THROW(ClopperPearson(11, 10), ApiError);
  EXPECT_THROW(ClopperPearsonLower(11, 10), ApiError);
  EXPECT_THROW(ClopperPearsonUpper(1, 0), ApiError);
  for (double bad : {0.0, 1.0, -0.5, 1.5, std::nan("")}) {
    EXPECT_THROW(ClopperPearson(5, 10, bad), ApiError);
    EXPECT_THROW(ClopperPearsonLower(5, 10, bad), ApiError);
    EXPECT_THROW(ClopperPearsonUpper(5, 10, bad), ApiError);
  }
}

TEST(DemonstrationTrials, ThreeSigmaAt95PercentWithZeroFailures) {
  // ln(0.05) / ln(0.9973) = 1108.03, so 1108 zero-failure trials give a
  // one-sided 95 % lower bound of 0.99729992, just short of 0.9973; the
  // smallest sufficient campaign is 1109 trials. (The often quoted "1108"
  // rounds the ratio instead of taking its ceiling.)
  EXPECT_EQ(DemonstrationTrials(0.9973, 0.95), 1109u);
  EXPECT_LT(ClopperPearsonLower(1108, 1108, 0.95), 0.9973);
  EXPECT_NEAR(ClopperPearsonLower(1108, 1108, 0.95), 0.99729992, 1e-8);
  EXPECT_GE(ClopperPearsonLower(1109, 1109, 0.95), 0.9973);
  // Other textbook success-run sizes: 0.99 at 95 % needs 299; 0.9 at 90 % needs 22.
  EXPECT_EQ(DemonstrationTrials(0.99, 0.95), 299u);
  EXPECT_EQ(DemonstrationTrials(0.9, 0.9), 22u);
}

TEST(DemonstrationTrials, MatchesScipyScan) {
  const ReferenceData ref("demonstration.csv");
  ASSERT_GT(ref.cases().size(), 100u);
  for (const std::string& name : ref.cases()) {
    const std::vector<double>& row = ref.values(name, "row");
    const double target = row[0];
    const double c = row[1];
    const auto f = static_cast<std::uint64_t>(row[2]);
    const auto n = static_cast<std::uint64_t>(row[3]);
    EXPECT_EQ(DemonstrationTrials(target, c, f), n) << name;
    if (f == 0) {
      EXPECT_EQ(n, static_cast<std::uint64_t>(std::ceil(std::log(1.0 - c) / std::log(target))));
    }
  }
}

TEST(DemonstrationTrials, ResultIsTheSmallestPassingCampaign) {
  for (double target : {0.95, 0.999, 0.99999}) {
    for (std::uint64_t f : {0u, 3u, 20u}) {
      const std::uint64_t n = DemonstrationTrials(target, 0.95, f);
      EXPECT_GE(ClopperPearsonLower(n - f, n, 0.95), target);
      EXPECT_LT(ClopperPearsonLower(n - 1 - f, n - 1, 0.95), target);
    }
  }
}

TEST(AdditionalTrials, CountsWhatIsMissing) {
  EXPECT_EQ(AdditionalTrials(0, 0, 0.9973, 0.95), 1109u);
  EXPECT_EQ(AdditionalTrials(1000, 0, 0.9973, 0.95), 109u);
  EXPECT_EQ(AdditionalTrials(1109, 0, 0.9973, 0.95), 0u);
  EXPECT_EQ(AdditionalTrials(5000, 0, 0.9973, 0.95), 0u);
  // With two failures the bar rises: DemonstrationTrials(0.9973, 0.95, 2) - 1000.
  const std::uint64_t with_two = DemonstrationTrials(0.9973, 0.95, 2);
  EXPECT_GT(with_two, 1109u);
  EXPECT_EQ(AdditionalTrials(1000, 2, 0.9973, 0.95), with_two - 1000);
  EXPECT_THROW(AdditionalTrials(10, 11, 0.9973, 0.95), ApiError);
}

TEST(DemonstrationTrials, RejectsMisuse) {
  for (double bad : {0.0, 1.0, 1.2, std::nan("")}) {
    EXPECT_THROW(DemonstrationTrials(bad, 0.95), ApiError);
    EXPECT_THROW(DemonstrationTrials(0.99, bad), ApiError);
  }
  // A target this close to 1 needs more than 2^53 trials.
  EXPECT_THROW(DemonstrationTrials(1.0 - 1e-16, 0.95), ApiError);
}

}  // namespace
}  // namespace corridor::reports
