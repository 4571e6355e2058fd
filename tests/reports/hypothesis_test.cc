#include "reports/hypothesis.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "core/common/error.h"
#include "tests/reports/reference_data.h"

namespace corridor::reports {
namespace {

using testing::ReferenceData;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// p-values are compared relatively: they span many orders of magnitude.
void expect_p(double got, double expected, double rel, const std::string& what) {
  EXPECT_NEAR(got, expected, rel * expected + 1e-300) << what;
}

TEST(RateTests, MatchScipy) {
  const ReferenceData ref("proportions.csv");
  ASSERT_GE(ref.cases().size(), 15u);
  for (const std::string& name : ref.cases()) {
    SCOPED_TRACE(name);
    const std::vector<double>& row = ref.values(name, "row");
    ASSERT_EQ(row.size(), 9u);
    const auto be = static_cast<std::uint64_t>(row[0]);
    const auto bn = static_cast<std::uint64_t>(row[1]);
    const auto ce = static_cast<std::uint64_t>(row[2]);
    const auto cn = static_cast<std::uint64_t>(row[3]);
    const TestResult z = TwoProportionZTest(be, bn, ce, cn);
    EXPECT_NEAR(z.shift, row[4], 1e-15);
    EXPECT_NEAR(z.statistic, row[5], 1e-12 * std::abs(row[5]) + 1e-15);
    expect_p(z.p_value, row[6], 1e-10, "z-test p");
    const TestResult f = FisherExactTest(be, bn, ce, cn);
    EXPECT_NEAR(f.shift, row[4], 1e-15);
    if (std::isnan(row[7])) {
      EXPECT_TRUE(std::isnan(f.statistic));
    } else if (std::isinf(row[7])) {
      EXPECT_TRUE(std::isinf(f.statistic));
    } else {
      EXPECT_NEAR(f.statistic, row[7], 1e-14 * row[7]);
    }
    expect_p(f.p_value, row[8], 1e-9, "Fisher p");
  }
}

TEST(RateTests, KnownFisherValue) {
  // Fisher's tea-tasting table [[3, 1], [1, 3]]: two-sided p = 34/70.
  const TestResult f = FisherExactTest(1, 4, 3, 4);
  EXPECT_NEAR(f.p_value, 34.0 / 70.0, 1e-14);
  EXPECT_DOUBLE_EQ(f.statistic, 9.0);
  EXPECT_DOUBLE_EQ(f.shift, 0.5);
}

TEST(RateTests, NoEventsAnywhereMeansNoDifference) {
  const TestResult z = TwoProportionZTest(0, 500, 0, 700);
  EXPECT_EQ(z.statistic, 0.0);
  EXPECT_EQ(z.p_value, 1.0);
  EXPECT_EQ(z.shift, 0.0);
  const TestResult f = FisherExactTest(0, 500, 0, 700);
  EXPECT_TRUE(std::isnan(f.statistic));
  EXPECT_EQ(f.p_value, 1.0);
}

TEST(RateTests, RejectMisuse) {
  EXPECT_THROW(TwoProportionZTest(0, 0, 1, 10), ApiError);
  EXPECT_THROW(TwoProportionZTest(1, 10, 11, 10), ApiError);
  EXPECT_THROW(FisherExactTest(1, 10, 1, 0), ApiError);
  EXPECT_THROW(FisherExactTest(5, 4, 1, 10), ApiError);
  EXPECT_THROW(FisherExactTest(1, 2000000000, 1, 2000000000), ApiError);
}

TEST(SampleTests, MatchScipy) {
  const ReferenceData ref("samples.csv");
  int checked = 0;
  for (const std::string& name : ref.cases()) {
    SCOPED_TRACE(name);
    const std::vector<double>& b = ref.values(name, "baseline");
    const std::vector<double>& c = ref.values(name, "candidate");
    const std::vector<double>& ks_ref = ref.values(name, "ks");
    const std::vector<double>& mw_ref = ref.values(name, "mw");
    const double shift = ref.scalar(name, "median_shift");

    ASSERT_EQ(ks_ref.size(), 4u);
    const TestResult ks = KsTwoSample(b, c);
    EXPECT_NEAR(ks.statistic, ks_ref[0], 1e-14);
    expect_p(ks.p_value, ks_ref[3], 1e-10, "KS p (automatic = exact here)");
    EXPECT_NEAR(ks.shift, shift, 1e-14);
    const TestResult exact = KsTwoSample(b, c, KsMethod::exact);
    EXPECT_EQ(exact.p_value, ks.p_value);
    EXPECT_EQ(exact.statistic, ks.statistic);
    const TestResult limit = KsTwoSample(b, c, KsMethod::asymptotic);
    EXPECT_EQ(limit.statistic, ks.statistic);
    expect_p(limit.p_value, ks_ref[1], 1e-10, "KS p (kstwobign)");

    const TestResult mw = MannWhitneyU(b, c);
    EXPECT_EQ(mw.statistic, mw_ref[0]);
    expect_p(mw.p_value, mw_ref[1], 1e-10, "Mann-Whitney p");
    EXPECT_NEAR(mw.shift, shift, 1e-14);
    ++checked;
  }
  EXPECT_EQ(checked, 15);
}

TEST(SampleTests, StatisticsAreSymmetricAndUComplements) {
  const std::vector<double> b{1.0, 2.0, 2.0, 5.0, 7.0};
  const std::vector<double> c{2.0, 3.0, 8.0, 9.0};
  const TestResult forward = MannWhitneyU(b, c);
  const TestResult backward = MannWhitneyU(c, b);
  EXPECT_DOUBLE_EQ(forward.statistic + backward.statistic, 20.0);
  EXPECT_DOUBLE_EQ(forward.p_value, backward.p_value);
  EXPECT_DOUBLE_EQ(forward.shift, -backward.shift);
  EXPECT_DOUBLE_EQ(KsTwoSample(b, c).statistic, KsTwoSample(c, b).statistic);
  // Identical samples: no evidence of a difference at all.
  EXPECT_EQ(KsTwoSample(b, b).statistic, 0.0);
  EXPECT_EQ(KsTwoSample(b, b).p_value, 1.0);
  EXPECT_EQ(MannWhitneyU(b, b).p_value, 1.0);
  const std::vector<double> same{4.0, 4.0, 4.0};
  EXPECT_EQ(MannWhitneyU(same, same).p_value, 1.0);
}

TEST(SampleTests, KsExactCountsLatticePaths) {
  // Disjoint samples of sizes m and n reach D = 1 on exactly two of the
  // C(m + n, m) equally likely orderings.
  const std::vector<double> low{0.0, 1.0, 2.0, 3.0};
  const std::vector<double> high{10.0, 11.0, 12.0, 13.0, 14.0, 15.0};
  EXPECT_NEAR(KsTwoSample(low, high, KsMethod::exact).p_value, 2.0 / 210.0, 1e-15);
  // One value each: D = 1 always.
  EXPECT_NEAR(KsTwoSample(std::vector<double>{0.0}, std::vector<double>{1.0}).p_value, 1.0, 1e-15);
}

TEST(SampleTests, KsAutomaticSwitchesToTheLimitAboveTenThousand) {
  for (const std::size_t n : {kKsExactMaxSize, kKsExactMaxSize + 1}) {
    std::vector<double> b(n);
    std::vector<double> c(n);
    for (std::size_t i = 0; i < n; ++i) {
      // Two interleaved grids, the candidate's slightly stretched: D = 0.02.
      b[i] = static_cast<double>(i);
      c[i] = static_cast<double>(i) * 1.02 + 0.5;
    }
    const TestResult automatic = KsTwoSample(b, c);
    const TestResult exact = KsTwoSample(b, c, KsMethod::exact);
    const TestResult limit = KsTwoSample(b, c, KsMethod::asymptotic);
    EXPECT_NE(exact.p_value, limit.p_value);
    EXPECT_NEAR(exact.p_value, limit.p_value, 0.05 * limit.p_value);
    EXPECT_EQ(automatic.p_value, n <= kKsExactMaxSize ? exact.p_value : limit.p_value) << n;
  }
}

TEST(SampleTests, DropNansAndRejectEmptySamples) {
  const std::vector<double> b{1.0, kNaN, 3.0, 2.0};
  const std::vector<double> b_clean{1.0, 3.0, 2.0};
  const std::vector<double> c{2.5, 4.0, kNaN, 5.0};
  const std::vector<double> c_clean{2.5, 4.0, 5.0};
  EXPECT_EQ(MannWhitneyU(b, c).statistic, MannWhitneyU(b_clean, c_clean).statistic);
  EXPECT_EQ(KsTwoSample(b, c).p_value, KsTwoSample(b_clean, c_clean).p_value);
  const std::vector<double> none{kNaN};
  EXPECT_THROW(KsTwoSample(none, c), ApiError);
  EXPECT_THROW(KsTwoSample(b, std::vector<double>{}), ApiError);
  EXPECT_THROW(MannWhitneyU(none, c), ApiError);
  const std::vector<double> big(100001, 1.0);
  EXPECT_THROW(KsTwoSample(big, big, KsMethod::exact), ApiError);
  EXPECT_EQ(KsTwoSample(big, big).p_value, 1.0);
}

}  // namespace
}  // namespace corridor::reports
