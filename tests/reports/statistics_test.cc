#include "reports/statistics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "core/common/error.h"
#include "tests/reports/reference_data.h"

namespace corridor::reports {
namespace {

using testing::ReferenceData;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

double mean_abs(const std::vector<double>& x) {
  double s = 0.0;
  std::size_t n = 0;
  for (double v : x) {
    if (!std::isnan(v)) {
      s += std::abs(v);
      ++n;
    }
  }
  return n == 0 ? 0.0 : s / static_cast<double>(n);
}

TEST(Summarize, MatchesNumpyOnReferenceSamples) {
  const ReferenceData ref("summary.csv");
  int checked = 0;
  for (const std::string& name : ref.cases()) {
    if (name == "random_percents_257") continue;
    SCOPED_TRACE(name);
    const std::vector<double>& x = ref.values(name, "x");
    const std::vector<double>& percents = ref.values(name, "percents");
    const SampleSummary s = Summarize(x, percents);
    EXPECT_EQ(s.count, ref.count(name, "count"));
    EXPECT_EQ(s.nan_count, ref.count(name, "nan_count"));
    const double scale = mean_abs(x);
    EXPECT_NEAR(s.mean, ref.scalar(name, "mean"), 1e-13 * scale);
    const double std_ref = ref.scalar(name, "std");
    if (std::isnan(std_ref)) {
      EXPECT_TRUE(std::isnan(s.std));
    } else {
      EXPECT_NEAR(s.std, std_ref, 1e-11 * std_ref);
    }
    EXPECT_EQ(s.min, ref.scalar(name, "min"));
    EXPECT_EQ(s.max, ref.scalar(name, "max"));
    const std::vector<double>& expected = ref.values(name, "percentiles");
    ASSERT_EQ(s.percentiles.size(), expected.size());
    for (std::size_t i = 0; i < expected.size(); ++i) {
      EXPECT_EQ(s.percentiles[i].percent, percents[i]);
      EXPECT_DOUBLE_EQ(s.percentiles[i].value, expected[i]) << "percent " << percents[i];
    }
    ++checked;
  }
  EXPECT_EQ(checked, 8);
}

TEST(Summarize, LargeOffsetKeepsTheSpread) {
  // 1e9 plus noise of 1e-3: a one-pass sum of squares would lose every digit.
  const ReferenceData ref("summary.csv");
  const SampleSummary s = Summarize(ref.values("offset_1e9", "x"));
  const double exact = ref.scalar("offset_1e9", "std");
  EXPECT_GT(exact, 5e-4);
  EXPECT_NEAR(s.std, exact, 1e-9 * exact);
  EXPECT_NEAR(s.mean, ref.scalar("offset_1e9", "mean"), 1e-7);
}

TEST(Summarize, DefaultPercentilesAreTheReportOnes) {
  std::vector<double> x(1000);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = static_cast<double>(i + 1);
  const SampleSummary s = Summarize(x);
  ASSERT_EQ(s.percentiles.size(), 6u);
  const double expected_percents[] = {1.0, 5.0, 50.0, 95.0, 99.0, 99.865};
  // For 1..1000 the linear percentile is 1 + 999 p / 100.
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(s.percentiles[i].percent, expected_percents[i]);
    EXPECT_NEAR(s.percentiles[i].value, 1.0 + 9.99 * expected_percents[i], 1e-9);
  }
  EXPECT_DOUBLE_EQ(s.mean, 500.5);
  EXPECT_NEAR(s.std, std::sqrt(1000.0 * 1001.0 / 12.0), 1e-9);
}

TEST(Summarize, EmptyAndAllNanSamplesGiveNan) {
  for (const std::vector<double>& x : {std::vector<double>{}, std::vector<double>{kNaN, kNaN}}) {
    const SampleSummary s = Summarize(x);
    EXPECT_EQ(s.count, 0u);
    EXPECT_EQ(s.nan_count, x.size());
    EXPECT_TRUE(std::isnan(s.mean));
    EXPECT_TRUE(std::isnan(s.std));
    EXPECT_TRUE(std::isnan(s.min));
    EXPECT_TRUE(std::isnan(s.max));
    ASSERT_EQ(s.percentiles.size(), kReportPercentiles.size());
    for (const Percentile& p : s.percentiles) EXPECT_TRUE(std::isnan(p.value));
  }
}

TEST(Summarize, InfinitiesAreOrderedValues) {
  const SampleSummary s = Summarize(std::vector<double>{1.0, kInf, 2.0, kNaN});
  EXPECT_EQ(s.count, 3u);
  EXPECT_EQ(s.mean, kInf);
  EXPECT_TRUE(std::isnan(s.std));
  EXPECT_EQ(s.min, 1.0);
  EXPECT_EQ(s.max, kInf);
  EXPECT_EQ(s.percentiles[2].value, 2.0);  // the median
  EXPECT_TRUE(std::isnan(Summarize(std::vector<double>{-kInf, kInf}).mean));
}

TEST(Summarize, RejectsPercentsOutsideRange) {
  const std::vector<double> x{1.0, 2.0};
  for (double bad : {-0.1, 100.5, kNaN}) {
    const std::vector<double> p{50.0, bad};
    EXPECT_THROW(Summarize(x, p), ApiError);
    EXPECT_THROW(Percentiles(x, p), ApiError);
  }
}

TEST(Percentiles, MatchNumpyAtArbitraryPercents) {
  const ReferenceData ref("summary.csv");
  const std::vector<double>& x = ref.values("random_percents_257", "x");
  const std::vector<double>& ps = ref.values("random_percents_257", "percents");
  const std::vector<double>& expected = ref.values("random_percents_257", "percentiles");
  const std::vector<double> got = Percentiles(x, ps);
  ASSERT_EQ(got.size(), expected.size());
  for (std::size_t i = 0; i < got.size(); ++i) EXPECT_DOUBLE_EQ(got[i], expected[i]) << ps[i];
}

TEST(Percentiles, SmallKnownValues) {
  const std::vector<double> x{4.0, 1.0, 3.0, 2.0};
  EXPECT_DOUBLE_EQ(Median(x), 2.5);
  const std::vector<double> sorted{1.0, 2.0, 3.0, 4.0};
  EXPECT_DOUBLE_EQ(PercentileOfSorted(sorted, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(PercentileOfSorted(sorted, 100.0), 4.0);
  EXPECT_DOUBLE_EQ(PercentileOfSorted(sorted, 25.0), 1.75);
  EXPECT_DOUBLE_EQ(PercentileOfSorted(sorted, 90.0), 3.7);
  const std::vector<double> with_inf{1.0, kInf, kInf};
  EXPECT_EQ(PercentileOfSorted(with_inf, 75.0), kInf);
  EXPECT_THROW(PercentileOfSorted(std::vector<double>{}, 50.0), ApiError);
  EXPECT_THROW(Median(std::vector<double>{kNaN}), ApiError);
  EXPECT_THROW(Percentiles(std::vector<double>{}, std::vector<double>{50.0}), ApiError);
}

TEST(AverageRanks, TiesShareTheirMeanRank) {
  const std::vector<double> x{10.0, 20.0, 20.0, 30.0, 5.0, 20.0};
  const std::vector<double> r = AverageRanks(x);
  const std::vector<double> expected{2.0, 4.0, 4.0, 6.0, 1.0, 4.0};
  EXPECT_EQ(r, expected);
  EXPECT_THROW(AverageRanks(std::vector<double>{1.0, kNaN}), ApiError);
}

TEST(Spearman, MatchesScipy) {
  const ReferenceData ref("spearman.csv");
  for (const std::string& name : ref.cases()) {
    SCOPED_TRACE(name);
    const std::vector<double>& x = ref.values(name, "x");
    const std::vector<double>& y = ref.values(name, "y");
    const RankCorrelation r = Spearman(x, y);
    EXPECT_EQ(r.count, ref.count(name, "count"));
    const double rho = ref.scalar(name, "rho");
    EXPECT_NEAR(r.rho, rho, 1e-12);
    const double p = ref.scalar(name, "p_value");
    if (p == 0.0) {
      EXPECT_EQ(r.p_value, 0.0);
    } else {
      EXPECT_NEAR(r.p_value, p, 1e-9 * p + 1e-300);
    }
    // Ranks of the kept x values.
    std::vector<double> kept;
    for (std::size_t i = 0; i < x.size(); ++i) {
      if (!std::isnan(x[i]) && !std::isnan(y[i])) kept.push_back(x[i]);
    }
    EXPECT_EQ(AverageRanks(kept), ref.values(name, "ranks_x"));
  }
}

TEST(Spearman, DegenerateInputs) {
  const std::vector<double> x{1.0, 2.0, 3.0, 4.0};
  const std::vector<double> constant{2.0, 2.0, 2.0, 2.0};
  const RankCorrelation c = Spearman(x, constant);
  EXPECT_TRUE(std::isnan(c.rho));
  EXPECT_TRUE(std::isnan(c.p_value));
  const RankCorrelation two =
      Spearman(std::vector<double>{1.0, 2.0, kNaN}, std::vector<double>{3.0, 1.0, 7.0});
  EXPECT_EQ(two.count, 2u);
  EXPECT_DOUBLE_EQ(two.rho, -1.0);
  EXPECT_TRUE(std::isnan(two.p_value));
  const std::vector<double> cubes{1.0, 8.0, 27.0, 64.0};
  const RankCorrelation perfect = Spearman(x, cubes);
  EXPECT_DOUBLE_EQ(perfect.rho, 1.0);
  EXPECT_EQ(perfect.p_value, 0.0);
  EXPECT_THROW(Spearman(x, std::vector<double>{1.0}), ApiError);
}

TEST(EmpiricalCdf, StepsAtDistinctValues) {
  const EmpiricalCdf cdf = MakeEmpiricalCdf(std::vector<double>{3.0, 1.0, kNaN, 2.0, 2.0});
  EXPECT_EQ(cdf.count, 4u);
  EXPECT_EQ(cdf.nan_count, 1u);
  EXPECT_EQ(cdf.values, (std::vector<double>{1.0, 2.0, 3.0}));
  EXPECT_EQ(cdf.probabilities, (std::vector<double>{0.25, 0.75, 1.0}));
  EXPECT_EQ(cdf(0.5), 0.0);
  EXPECT_EQ(cdf(1.0), 0.25);
  EXPECT_EQ(cdf(2.5), 0.75);
  EXPECT_EQ(cdf(3.0), 1.0);
  EXPECT_EQ(cdf(kInf), 1.0);
  EXPECT_THROW(cdf(kNaN), ApiError);
  EXPECT_THROW(MakeEmpiricalCdf(std::vector<double>{kNaN})(0.0), ApiError);
}

TEST(Histogram, MatchesNumpy) {
  const ReferenceData ref("histogram.csv");
  for (const std::string& name : ref.cases()) {
    if (name == "explicit_edges") continue;
    SCOPED_TRACE(name);
    const std::vector<double>& x = ref.values(name, "x");
    const Histogram h = MakeHistogram(x, static_cast<std::size_t>(ref.count(name, "bins")));
    const std::vector<double>& edges = ref.values(name, "edges");
    const std::vector<double>& counts = ref.values(name, "counts");
    ASSERT_EQ(h.edges.size(), edges.size());
    for (std::size_t i = 0; i < edges.size(); ++i) EXPECT_DOUBLE_EQ(h.edges[i], edges[i]);
    ASSERT_EQ(h.counts.size(), counts.size());
    std::size_t total = 0;
    for (std::size_t i = 0; i < counts.size(); ++i) {
      EXPECT_EQ(static_cast<double>(h.counts[i]), counts[i]) << "bin " << i;
      total += h.counts[i];
    }
    EXPECT_EQ(h.outside, 0u);
    EXPECT_EQ(total + h.nan_count, x.size());

    const EmpiricalCdf cdf = MakeEmpiricalCdf(x);
    const std::vector<double>& at = ref.values(name, "cdf_at");
    const std::vector<double>& expected = ref.values(name, "cdf");
    for (std::size_t i = 0; i < at.size(); ++i) EXPECT_DOUBLE_EQ(cdf(at[i]), expected[i]);
  }
}

TEST(Histogram, ExplicitEdgesMatchNumpy) {
  const ReferenceData ref("histogram.csv");
  const Histogram h =
      MakeHistogram(ref.values("explicit_edges", "x"), ref.values("explicit_edges", "edges"));
  const std::vector<double>& counts = ref.values("explicit_edges", "counts");
  ASSERT_EQ(h.counts.size(), counts.size());
  for (std::size_t i = 0; i < counts.size(); ++i) {
    EXPECT_EQ(static_cast<double>(h.counts[i]), counts[i]) << "bin " << i;
  }
  EXPECT_EQ(h.outside, ref.count("explicit_edges", "outside"));
}

TEST(Histogram, EdgeCasesAndMisuse) {
  const Histogram empty = MakeHistogram(std::vector<double>{kNaN}, 2);
  EXPECT_EQ(empty.edges, (std::vector<double>{0.0, 0.5, 1.0}));
  EXPECT_EQ(empty.counts, (std::vector<std::size_t>{0, 0}));
  EXPECT_EQ(empty.nan_count, 1u);
  EXPECT_THROW(MakeHistogram(std::vector<double>{1.0}, 0), ApiError);
  EXPECT_THROW(MakeHistogram(std::vector<double>{1.0, kInf}, 3), ApiError);
  const std::vector<double> x{1.0};
  EXPECT_THROW(MakeHistogram(x, std::vector<double>{1.0}), ApiError);
  EXPECT_THROW(MakeHistogram(x, std::vector<double>{0.0, 2.0, 2.0}), ApiError);
  EXPECT_THROW(MakeHistogram(x, std::vector<double>{0.0, kInf}), ApiError);
}

}  // namespace
}  // namespace corridor::reports
