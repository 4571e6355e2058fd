#include "reports/sensitivity.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <span>
#include <vector>

#include "core/common/error.h"
#include "tests/reports/reference_data.h"

namespace corridor::reports {
namespace {

using testing::ReferenceData;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(StandardizedRegression, MatchesNumpyLeastSquares) {
  const ReferenceData ref("sensitivity.csv");
  for (const char* name : {"linear", "monotone", "with_nan"}) {
    SCOPED_TRACE(name);
    const std::vector<double>& y = ref.values(name, "y");
    std::vector<std::span<const double>> x;
    for (const char* column : {"x0", "x1", "x2", "x3"}) x.emplace_back(ref.values(name, column));
    for (const bool ranks : {false, true}) {
      const std::string tag = ranks ? "srrc" : "src";
      const RegressionResult r = StandardizedRegression(y, x, ranks);
      const std::vector<double>& expected = ref.values(name, tag);
      ASSERT_EQ(r.coefficients.size(), expected.size());
      for (std::size_t j = 0; j < expected.size(); ++j) {
        EXPECT_NEAR(r.coefficients[j], expected[j], 1e-10) << tag << " " << j;
      }
      EXPECT_NEAR(r.r_squared, ref.scalar(name, tag + "_r2"), 1e-10) << tag;
      EXPECT_EQ(r.count, ref.values(name, "count").front());
    }
  }
}

TEST(StandardizedRegression, LinearResponseIsExplainedExactly) {
  // y = 3 x0 - x1 exactly: R^2 = 1 and SRC_j = b_j sd(x_j) / sd(y).
  std::vector<double> x0, x1, y;
  for (int i = 0; i < 50; ++i) {
    x0.push_back(std::sin(0.7 * i));
    x1.push_back(std::cos(1.3 * i) * 4.0);
    y.push_back(3.0 * x0.back() - x1.back());
  }
  const RegressionResult r = StandardizedRegression(y, {x0, x1}, false);
  EXPECT_NEAR(r.r_squared, 1.0, 1e-12);
  // With exact linearity, sum_j SRC_j^2 + cross terms = 1; check the ratio
  // SRC_0 / SRC_1 = (3 sd0) / (-sd1).
  auto sd = [](const std::vector<double>& v) {
    double m = 0.0;
    for (double e : v) m += e;
    m /= static_cast<double>(v.size());
    double s = 0.0;
    for (double e : v) s += (e - m) * (e - m);
    return std::sqrt(s / static_cast<double>(v.size() - 1));
  };
  EXPECT_NEAR(r.coefficients[0] / r.coefficients[1], -3.0 * sd(x0) / sd(x1), 1e-10);
}

TEST(StandardizedRegression, ConstantInputAndTooFewRowsGiveNaN) {
  const std::vector<double> y{1, 3, 2, 5, 4, 7};
  const std::vector<double> c(6, 2.0);
  const std::vector<double> x{0.1, 0.35, 0.2, 0.6, 0.4, 0.8};
  const RegressionResult r = StandardizedRegression(y, {x, c}, false);
  EXPECT_TRUE(std::isnan(r.coefficients[1]));
  EXPECT_TRUE(std::isfinite(r.coefficients[0]));
  const RegressionResult few = StandardizedRegression(
      std::span(y).first(3), {std::span(x).first(3), std::span(c).first(3)}, false);
  EXPECT_TRUE(std::isnan(few.r_squared));
  EXPECT_THROW(StandardizedRegression(y, {std::span(x).first(3)}, false), ApiError);
}

TEST(MonteCarloFiltering, MatchesScipyKs) {
  const ReferenceData ref("sensitivity.csv");
  for (const char* name : {"filter_0", "filter_1"}) {
    SCOPED_TRACE(name);
    std::vector<bool> held;
    for (const double h : ref.values(name, "held")) held.push_back(h != 0.0);
    const FilteringResult f = MonteCarloFiltering(ref.values(name, "x"), held);
    const std::vector<double>& ks = ref.values(name, "ks");
    EXPECT_EQ(f.held, ref.values(name, "groups")[0]);
    EXPECT_EQ(f.broke, ref.values(name, "groups")[1]);
    EXPECT_NEAR(f.ks.statistic, ks[0], 1e-14);
    EXPECT_NEAR(f.ks.p_value, ks[1], 1e-9 * std::max(ks[1], 1e-300) + 1e-14);
    EXPECT_NEAR(f.ks.shift, ks[2], 1e-14);
  }
  // The driving input separates the groups; the other does not.
  std::vector<bool> held;
  for (const double h : ref.values("filter_0", "held")) held.push_back(h != 0.0);
  EXPECT_LT(MonteCarloFiltering(ref.values("filter_0", "x"), held).ks.p_value, 1e-6);
  EXPECT_GT(MonteCarloFiltering(ref.values("filter_1", "x"), held).ks.p_value, 0.01);
}

TEST(MonteCarloFiltering, EmptyGroupGivesNaN) {
  const std::vector<double> x{1, 2, 3};
  const FilteringResult f = MonteCarloFiltering(x, {true, true, true});
  EXPECT_EQ(f.broke, 0u);
  EXPECT_TRUE(std::isnan(f.ks.p_value));
  EXPECT_THROW(MonteCarloFiltering(x, {true}), ApiError);
}

TEST(ContainmentRadii, MatchNumpyPercentileOfRadialDistance) {
  const ReferenceData ref("sensitivity.csv");
  const std::vector<double> probs{0.5, 0.9, 0.99};
  for (const char* name : {"normal_400", "skewed_300", "heavy_200", "small_24"}) {
    SCOPED_TRACE(name);
    const std::vector<ContainmentRadius> r =
        ContainmentRadii(ref.values(name, "x"), ref.values(name, "y"), probs);
    const std::vector<double>& expected = ref.values(name, "radii");
    ASSERT_EQ(r.size(), 3u);
    for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(r[i].radius, expected[i], 1e-12);
  }
  // n (1 - p) >= 1 marks a supported radius: 24 points support 90 % but not 99 %.
  const std::vector<ContainmentRadius> small =
      ContainmentRadii(ref.values("small_24", "x"), ref.values("small_24", "y"), probs);
  EXPECT_TRUE(small[1].supported);
  EXPECT_FALSE(small[2].supported);
  EXPECT_THROW(ContainmentRadii(std::vector<double>{1.0}, std::vector<double>{1.0},
                                std::vector<double>{1.0}),
               ApiError);
}

TEST(ContainmentRadii, CircleOfPointsHasItsRadius) {
  // Points on circles of radius 1..10 (10 each): the 50 % radius is numpy's
  // linear percentile of 1,1,...,10 at 50, i.e. between the 50th and 51st
  // values (5 and 6) at position 49.5 -> 5.5.
  std::vector<double> x, y;
  for (int r = 1; r <= 10; ++r) {
    for (int k = 0; k < 10; ++k) {
      x.push_back(r * std::cos(0.6 * k));
      y.push_back(r * std::sin(0.6 * k));
    }
  }
  const std::vector<ContainmentRadius> c = ContainmentRadii(x, y, std::vector<double>{0.5});
  EXPECT_NEAR(c[0].radius, 5.5, 1e-12);
}

TEST(MardiaNormality, MatchesTextbookFormulas) {
  const ReferenceData ref("sensitivity.csv");
  for (const char* name : {"normal_400", "skewed_300", "heavy_200", "small_24"}) {
    SCOPED_TRACE(name);
    const NormalityTest t = MardiaNormality(ref.values(name, "x"), ref.values(name, "y"));
    const std::vector<double>& m = ref.values(name, "mardia");
    EXPECT_NEAR(t.skewness, m[0], 1e-10 * std::abs(m[0]) + 1e-13);
    EXPECT_NEAR(t.skewness_statistic, m[1], 1e-10 * std::abs(m[1]) + 1e-12);
    EXPECT_NEAR(t.skewness_p_value, m[2], 1e-9 * m[2] + 1e-15);
    EXPECT_NEAR(t.kurtosis, m[3], 1e-10 * m[3]);
    EXPECT_NEAR(t.kurtosis_z, m[4], 1e-9 * std::abs(m[4]) + 1e-12);
    EXPECT_NEAR(t.kurtosis_p_value, m[5], 1e-9 * m[5] + 1e-15);
  }
  // The normal sample passes at 5 %, the skewed and heavy-tailed ones do not.
  EXPECT_TRUE(MardiaNormality(ref.values("normal_400", "x"), ref.values("normal_400", "y")).normal);
  EXPECT_FALSE(
      MardiaNormality(ref.values("skewed_300", "x"), ref.values("skewed_300", "y")).normal);
  EXPECT_FALSE(MardiaNormality(ref.values("heavy_200", "x"), ref.values("heavy_200", "y")).normal);
}

TEST(MardiaNormality, DegenerateSamplesAreNotNormal) {
  const std::vector<double> x{1, 2, 3, 4};
  const std::vector<double> y{2, 4, 6, 8};  // collinear: singular covariance
  const NormalityTest t = MardiaNormality(x, y);
  EXPECT_FALSE(t.normal);
  EXPECT_TRUE(std::isnan(t.skewness));
  EXPECT_FALSE(MardiaNormality(std::vector<double>{1, kNaN}, std::vector<double>{1, 2}).normal);
  EXPECT_THROW(MardiaNormality(x, y, 1.5), ApiError);
}

TEST(ConvexHull, KeepsTheCornersOfASquare) {
  std::vector<std::pair<double, double>> p{{0, 0}, {2, 0},     {2, 2}, {0, 2},   {1, 1},
                                           {1, 0}, {0.5, 1.5}, {2, 2}, {kNaN, 0}};
  const auto hull = ConvexHull(p);
  const std::vector<std::pair<double, double>> expected{{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  EXPECT_EQ(hull, expected);
}

}  // namespace
}  // namespace corridor::reports
