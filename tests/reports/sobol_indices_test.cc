#include "reports/sobol_indices.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "core/common/error.h"

namespace corridor::reports {
namespace {

using Model = std::function<double(const std::vector<double>&)>;

// A Saltelli design of n rows over d inputs, each input drawn by `draw` from
// its own uniform, built here independently of dispersions/saltelli_design
// (so a mistake there cannot hide one here), and the model evaluated on it.
SaltelliOutputs Evaluate(const Model& f, std::size_t d, std::size_t n, std::uint64_t seed,
                         const std::function<double(double)>& draw) {
  std::mt19937_64 engine(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  SaltelliOutputs y;
  y.ab.assign(d, {});
  std::vector<double> a(d), b(d), mixed(d);
  for (std::size_t j = 0; j < n; ++j) {
    for (std::size_t i = 0; i < d; ++i) a[i] = draw(u(engine));
    for (std::size_t i = 0; i < d; ++i) b[i] = draw(u(engine));
    y.a.push_back(f(a));
    y.b.push_back(f(b));
    for (std::size_t i = 0; i < d; ++i) {
      mixed = a;
      mixed[i] = b[i];
      y.ab[i].push_back(f(mixed));
    }
  }
  return y;
}

double Ishigami(const std::vector<double>& x) {
  constexpr double a = 7.0;
  constexpr double b = 0.1;
  return std::sin(x[0]) + a * std::sin(x[1]) * std::sin(x[1]) +
         b * std::pow(x[2], 4) * std::sin(x[0]);
}

// The Ishigami function's indices in closed form (a = 7, b = 0.1, inputs
// uniform on [-pi, pi]; Ishigami and Homma 1990, Sobol' and Levitan 1999).
struct IshigamiIndices {
  double first[3];
  double total[3];
};
IshigamiIndices IshigamiAnalytic() {
  constexpr double a = 7.0;
  constexpr double b = 0.1;
  const double pi4 = std::pow(std::numbers::pi, 4);
  const double pi8 = pi4 * pi4;
  const double v1 = 0.5 * (1.0 + b * pi4 / 5.0) * (1.0 + b * pi4 / 5.0);
  const double v2 = a * a / 8.0;
  const double v13 = 8.0 * b * b * pi8 / 225.0;
  const double v = v1 + v2 + v13;  // = a^2/8 + b pi^4/5 + b^2 pi^8/18 + 1/2
  return {{v1 / v, v2 / v, 0.0}, {(v1 + v13) / v, v2 / v, v13 / v}};
}

double OnMinusPiPi(double u) { return std::numbers::pi * (2.0 * u - 1.0); }

TEST(SobolIndices, IshigamiMatchesTheClosedForm) {
  const IshigamiIndices exact = IshigamiAnalytic();
  // The published values, as a check of the closed form itself.
  EXPECT_NEAR(exact.first[0], 0.3139, 1e-4);
  EXPECT_NEAR(exact.first[1], 0.4424, 1e-4);
  EXPECT_NEAR(exact.total[0], 0.5576, 1e-4);
  EXPECT_NEAR(exact.total[2], 0.2437, 1e-4);

  const SaltelliOutputs y = Evaluate(Ishigami, 3, 1 << 15, 7, OnMinusPiPi);
  SobolOptions o;
  o.bootstrap_resamples = 200;
  const SobolIndices s = EstimateSobolIndices(y, o);
  ASSERT_EQ(s.rows, std::size_t{1} << 15);
  const double v_exact = 49.0 / 8.0 + 0.1 * std::pow(std::numbers::pi, 4) / 5.0 +
                         0.01 * std::pow(std::numbers::pi, 8) / 18.0 + 0.5;
  EXPECT_NEAR(s.variance, v_exact, 0.03 * v_exact);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(s.first_order[i].estimate, exact.first[i], 0.02) << "S_" << i + 1;
    EXPECT_NEAR(s.total[i].estimate, exact.total[i], 0.02) << "S_T" << i + 1;
    // The intervals hold the estimate, are narrow at this N, and hold the
    // exact value.
    EXPECT_LE(s.first_order[i].lower, s.first_order[i].estimate);
    EXPECT_GE(s.first_order[i].upper, s.first_order[i].estimate);
    EXPECT_LT(s.first_order[i].upper - s.first_order[i].lower, 0.06);
    EXPECT_LT(s.total[i].upper - s.total[i].lower, 0.06);
    EXPECT_LE(s.total[i].lower, exact.total[i] + 1e-3);
    EXPECT_GE(s.total[i].upper, exact.total[i] - 1e-3);
  }
}

// y = sum c_i x_i with independent inputs: S_i = S_Ti = c_i^2 var(x_i) /
// sum_k c_k^2 var(x_k), here with normal inputs of unit variance.
TEST(SobolIndices, LinearModelMatchesTheClosedForm) {
  const std::vector<double> c = {1.0, -2.0, 3.0, 0.0};
  const Model linear = [&](const std::vector<double>& x) {
    double y = 10.0;
    for (std::size_t i = 0; i < c.size(); ++i) y += c[i] * x[i];
    return y;
  };
  const auto normal = [](double u) {
    // The standard normal quantile by bisection on erfc, independent of the
    // dispersions' quantile.
    double lo = -9.0;
    double hi = 9.0;
    for (int k = 0; k < 80; ++k) {
      const double mid = 0.5 * (lo + hi);
      (0.5 * std::erfc(-mid / std::numbers::sqrt2) < u ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  };
  const SaltelliOutputs y = Evaluate(linear, 4, 20000, 11, normal);
  const SobolIndices s = EstimateSobolIndices(y);
  const double sum = 1.0 + 4.0 + 9.0;
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(s.first_order[i].estimate, c[i] * c[i] / sum, 0.02) << i;
    EXPECT_NEAR(s.total[i].estimate, c[i] * c[i] / sum, 0.02) << i;
  }
  // An input the model ignores: A_B^(4) equals A row by row, so both
  // estimators are exactly 0, and so is every bootstrap resample.
  EXPECT_EQ(s.first_order[3].estimate, 0.0);
  EXPECT_EQ(s.total[3].estimate, 0.0);
  EXPECT_EQ(s.total[3].lower, 0.0);
  EXPECT_EQ(s.total[3].upper, 0.0);
  EXPECT_NEAR(s.variance, sum, 0.03 * sum);
}

TEST(SobolIndices, AreInvariantUnderScalingAndShiftingTheOutput) {
  SaltelliOutputs y = Evaluate(Ishigami, 3, 500, 3, OnMinusPiPi);
  const SobolIndices s = EstimateSobolIndices(y);
  for (auto* v : {&y.a, &y.b, &y.ab[0], &y.ab[1], &y.ab[2]}) {
    for (double& x : *v) x = -4.0 * x + 1e3;
  }
  const SobolIndices t = EstimateSobolIndices(y);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(t.first_order[i].estimate, s.first_order[i].estimate, 1e-9);
    EXPECT_NEAR(t.total[i].estimate, s.total[i].estimate, 1e-9);
    EXPECT_NEAR(t.total[i].lower, s.total[i].lower, 1e-9);
    EXPECT_NEAR(t.first_order[i].upper, s.first_order[i].upper, 1e-9);
  }
}

// The 95 % bootstrap intervals of a linear model's total indices hold the
// exact value in most replicate designs of 200 rows (the percentile
// bootstrap is approximate, so the test asks for at least 85 %).
TEST(SobolIndices, BootstrapIntervalsCoverTheExactValue) {
  const Model linear = [](const std::vector<double>& x) { return x[0] + 2.0 * x[1]; };
  SobolOptions o;
  o.bootstrap_resamples = 300;
  int covered_total = 0;
  int covered_first = 0;
  constexpr int kReplicates = 200;
  for (int k = 0; k < kReplicates; ++k) {
    const SaltelliOutputs y =
        Evaluate(linear, 2, 200, 1000 + static_cast<std::uint64_t>(k), [](double u) { return u; });
    o.bootstrap_seed = static_cast<std::uint64_t>(k);
    const SobolIndices s = EstimateSobolIndices(y, o);
    covered_total += s.total[1].lower <= 0.8 && 0.8 <= s.total[1].upper;
    covered_first += s.first_order[1].lower <= 0.8 && 0.8 <= s.first_order[1].upper;
  }
  EXPECT_GE(covered_total, kReplicates * 85 / 100);
  EXPECT_GE(covered_first, kReplicates * 85 / 100);
  EXPECT_LE(covered_total, kReplicates);
}

TEST(SobolIndices, ConstantOutputHasNoIndices) {
  SaltelliOutputs y;
  y.a = {1.0, 1.0, 1.0};
  y.b = y.a;
  y.ab = {y.a};
  const SobolIndices s = EstimateSobolIndices(y);
  EXPECT_EQ(s.variance, 0.0);
  EXPECT_TRUE(std::isnan(s.first_order[0].estimate));
  EXPECT_TRUE(std::isnan(s.total[0].upper));
}

TEST(SobolIndices, RejectsBadInput) {
  SaltelliOutputs y;
  y.a = {1.0, 2.0};
  y.b = {2.0, 1.0};
  EXPECT_THROW(EstimateSobolIndices(y), ApiError);  // no A_B matrix
  y.ab = {{1.0}};
  EXPECT_THROW(EstimateSobolIndices(y), ApiError);  // lengths differ
  y.ab = {{1.0, std::numeric_limits<double>::quiet_NaN()}};
  EXPECT_THROW(EstimateSobolIndices(y), ApiError);
  y.ab = {{1.0, 2.0}};
  SobolOptions o;
  o.confidence = 1.0;
  EXPECT_THROW(EstimateSobolIndices(y, o), ApiError);
  o.confidence = 0.95;
  o.bootstrap_resamples = 0;
  EXPECT_THROW(EstimateSobolIndices(y, o), ApiError);
}

}  // namespace
}  // namespace corridor::reports
