#include "dispersions/distribution.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/common/error.h"
#include "dispersions/random_stream.h"
#include "tests/dispersions/reference_data.h"

namespace corridor::dispersions {
namespace {

using testing::ReadReferenceCsv;

TEST(ScalarDistribution, FixedIgnoresItsUniform) {
  const ScalarDistribution d = ScalarDistribution::Fixed(3.5);
  EXPECT_FALSE(d.IsRandom());
  EXPECT_EQ(d.KindName(), "fixed");
  EXPECT_EQ(d.Quantile(0.01), 3.5);
  EXPECT_EQ(d.Quantile(0.99), 3.5);
  EXPECT_EQ(d.Mean(), 3.5);
  EXPECT_EQ(d.Variance(), 0.0);
  EXPECT_THROW(d.Quantile(0.0), ApiError);
}

TEST(ScalarDistribution, UniformQuantileAndMoments) {
  const ScalarDistribution d = ScalarDistribution::Uniform(-200.0, 200.0);
  EXPECT_TRUE(d.IsRandom());
  EXPECT_DOUBLE_EQ(d.Quantile(0.5), 0.0);
  EXPECT_DOUBLE_EQ(d.Quantile(0.25), -100.0);
  EXPECT_DOUBLE_EQ(d.Quantile(0.875), 150.0);
  EXPECT_DOUBLE_EQ(d.Mean(), 0.0);
  EXPECT_DOUBLE_EQ(d.Variance(), 400.0 * 400.0 / 12.0);
  EXPECT_GE(d.LowestValue(), -200.0);
  EXPECT_LE(d.HighestValue(), 200.0);
  EXPECT_NEAR(d.LowestValue(), -200.0, 1e-12);
}

TEST(ScalarDistribution, NormalQuantileMatchesScipy) {
  const ScalarDistribution d = ScalarDistribution::Normal(2.0, 1.67);
  for (const auto& row : ReadReferenceCsv("normal_quantile.csv")) {
    const double u = std::stod(row[0]);
    const double z = std::stod(row[1]);
    EXPECT_NEAR(d.Quantile(u), 2.0 + 1.67 * z, 1e-12 * std::max(1.0, std::abs(z)));
  }
  EXPECT_DOUBLE_EQ(d.Mean(), 2.0);
  EXPECT_DOUBLE_EQ(d.Variance(), 1.67 * 1.67);
}

TEST(ScalarDistribution, TruncatedNormalMatchesScipy) {
  const auto rows = ReadReferenceCsv("truncated_normal.csv");
  ASSERT_GT(rows.size(), 40U);
  for (const auto& row : rows) {
    const double mean = std::stod(row[0]);
    const double sd = std::stod(row[1]);
    const double lo = std::stod(row[2]);
    const double hi = std::stod(row[3]);
    const double u = std::stod(row[4]);
    const ScalarDistribution d = ScalarDistribution::TruncatedNormal(mean, sd, lo, hi);
    const std::string where =
        "N(" + row[0] + ", " + row[1] + ") on [" + row[2] + ", " + row[3] + "] at u = " + row[4];
    // Quantiles agree to 1e-9 of the interval width (both sides are
    // accurate to near machine precision away from the deep tails).
    EXPECT_NEAR(d.Quantile(u), std::stod(row[5]), 1e-9 * (hi - lo)) << where;
    EXPECT_NEAR(d.Mean(), std::stod(row[6]), 1e-9 * (hi - lo)) << where;
    EXPECT_NEAR(d.Variance(), std::stod(row[7]), 1e-8 * std::stod(row[7])) << where;
  }
}

TEST(ScalarDistribution, TruncatedNormalStaysInsideAndIsMonotone) {
  const ScalarDistribution d = ScalarDistribution::TruncatedNormal(0.0, 1.0, 0.5, 9.0);
  double previous = d.Quantile(kMinOpenUnit);
  EXPECT_GE(previous, 0.5);
  for (int i = 1; i <= 1000; ++i) {
    const double u = std::min(kMaxOpenUnit, i / 1000.0);
    const double x = d.Quantile(u);
    EXPECT_GE(x, previous);
    EXPECT_LE(x, 9.0);
    previous = x;
  }
}

TEST(ScalarDistribution, RejectsInvalidParameters) {
  EXPECT_THROW(ScalarDistribution::Uniform(1.0, 1.0), ApiError);
  EXPECT_THROW(ScalarDistribution::Uniform(2.0, 1.0), ApiError);
  EXPECT_THROW(ScalarDistribution::Normal(0.0, 0.0), ApiError);
  EXPECT_THROW(ScalarDistribution::Normal(0.0, -1.0), ApiError);
  EXPECT_THROW(ScalarDistribution::Normal(std::nan(""), 1.0), ApiError);
  EXPECT_THROW(ScalarDistribution::TruncatedNormal(0.0, 1.0, 1.0, -1.0), ApiError);
  // 60 standard deviations out: no representable probability.
  EXPECT_THROW(ScalarDistribution::TruncatedNormal(0.0, 1.0, 60.0, 61.0), ApiError);
  EXPECT_THROW(ScalarDistribution::Fixed(INFINITY), ApiError);
}

TEST(ScalarDistribution, SampleMomentsMatchTheAnalyticOnes) {
  // 100000 pseudo-random draws; the sample mean has standard error
  // sqrt(Var / n) and the sample variance about Var sqrt(2 / n) (an upper
  // bound here: these distributions are no heavier-tailed than the normal).
  constexpr std::size_t kN = 100000;
  const std::vector<ScalarDistribution> cases = {
      ScalarDistribution::Uniform(-5.0, 5.0), ScalarDistribution::Normal(1.0, 2.0),
      ScalarDistribution::TruncatedNormal(0.0, 1.0, -0.5, 2.0)};
  for (const auto& d : cases) {
    RandomStream stream(5, 0, 1, 0);
    double sum = 0.0;
    double sum2 = 0.0;
    for (std::size_t i = 0; i < kN; ++i) {
      const double x = d.Quantile(stream.NextUniform());
      sum += x;
      sum2 += x * x;
    }
    const double n = static_cast<double>(kN);
    const double mean = sum / n;
    const double var = (sum2 - n * mean * mean) / (n - 1.0);
    EXPECT_NEAR(mean, d.Mean(), 5 * std::sqrt(d.Variance() / n)) << d.KindName();
    EXPECT_NEAR(var, d.Variance(), 5 * d.Variance() * std::sqrt(2.0 / n)) << d.KindName();
  }
}

TEST(MultivariateNormal, FactorReproducesTheCovariance) {
  Eigen::Matrix3d c;
  c << 4.0, 1.2, -0.6, 1.2, 9.0, 0.9, -0.6, 0.9, 1.0;
  const MultivariateNormal mvn(Eigen::Vector3d(1.0, 2.0, 3.0), c);
  EXPECT_LT((mvn.factor() * mvn.factor().transpose() - c).cwiseAbs().maxCoeff(), 1e-12);
  // Plain Cholesky: lower triangular.
  EXPECT_EQ(mvn.factor()(0, 1), 0.0);
  const Eigen::VectorXd x = mvn.FromUniforms({0.5, 0.5, 0.5});
  EXPECT_LT((x - Eigen::Vector3d(1.0, 2.0, 3.0)).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(MultivariateNormal, SampleCovarianceMatches) {
  Eigen::Matrix2d c;
  c << 40000.0, 0.8 * 200.0 * 20.0, 0.8 * 200.0 * 20.0, 400.0;
  const MultivariateNormal mvn(Eigen::Vector2d(0.0, 0.0), c);
  constexpr std::size_t kN = 50000;
  Eigen::Matrix2d s = Eigen::Matrix2d::Zero();
  Eigen::Vector2d m = Eigen::Vector2d::Zero();
  for (std::size_t k = 0; k < kN; ++k) {
    const RandomStream stream(11, k, stream_purpose::kGroup, 0);
    const Eigen::VectorXd x = mvn.FromUniforms({stream.UniformAt(0), stream.UniformAt(1)});
    m += x;
    s += x * x.transpose();
  }
  const double n = static_cast<double>(kN);
  m /= n;
  s = (s - n * m * m.transpose()) / (n - 1.0);
  // Var(s_ij) = (C_ij^2 + C_ii C_jj) / n for normal data; 5 standard errors.
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(m(i), 0.0, 5 * std::sqrt(c(i, i) / n));
    for (int j = 0; j < 2; ++j) {
      const double se = std::sqrt((c(i, j) * c(i, j) + c(i, i) * c(j, j)) / n);
      EXPECT_NEAR(s(i, j), c(i, j), 5 * se) << i << "," << j;
    }
  }
}

TEST(MultivariateNormal, AcceptsSingularSemiDefinite) {
  // Perfectly correlated: x2 = 2 x1.
  Eigen::Matrix2d c;
  c << 1.0, 2.0, 2.0, 4.0;
  const MultivariateNormal mvn(Eigen::Vector2d(0.0, 0.0), c);
  EXPECT_LT((mvn.factor() * mvn.factor().transpose() - c).cwiseAbs().maxCoeff(), 1e-12);
  const Eigen::VectorXd x = mvn.FromUniforms({0.9, 0.3});
  EXPECT_NEAR(x(1), 2.0 * x(0), 1e-12);
}

TEST(MultivariateNormal, RejectsInvalidMatrices) {
  Eigen::Matrix2d not_psd;
  not_psd << 1.0, 2.0, 2.0, 1.0;  // eigenvalues 3 and -1
  try {
    MultivariateNormal(Eigen::Vector2d(0.0, 0.0), not_psd);
    FAIL() << "accepted an indefinite matrix";
  } catch (const ApiError& e) {
    EXPECT_NE(std::string(e.what()).find("not positive semi-definite"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("-1"), std::string::npos);
  }
  Eigen::Matrix2d asymmetric;
  asymmetric << 1.0, 0.5, 0.2, 1.0;
  EXPECT_THROW(MultivariateNormal(Eigen::Vector2d(0.0, 0.0), asymmetric), ApiError);
  EXPECT_THROW(MultivariateNormal(Eigen::Vector3d(0.0, 0.0, 0.0), Eigen::Matrix2d::Identity()),
               ApiError);
  Eigen::Matrix2d bad_correlation;
  bad_correlation << 1.0, 1.5, 1.5, 1.0;
  EXPECT_THROW(MultivariateNormal::FromCorrelation(Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1),
                                                   bad_correlation),
               ApiError);
  Eigen::Matrix3d indefinite_correlation;  // pairwise valid, jointly impossible
  indefinite_correlation << 1.0, 0.9, -0.9, 0.9, 1.0, 0.9, -0.9, 0.9, 1.0;
  EXPECT_THROW(MultivariateNormal::FromCorrelation(
                   Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 1), indefinite_correlation),
               ApiError);
}

TEST(MultivariateNormal, FromCorrelationBuildsTheCovariance) {
  Eigen::Matrix2d r;
  r << 1.0, -0.5, -0.5, 1.0;
  const MultivariateNormal mvn =
      MultivariateNormal::FromCorrelation(Eigen::Vector2d(1.0, 2.0), Eigen::Vector2d(3.0, 4.0), r);
  EXPECT_DOUBLE_EQ(mvn.covariance()(0, 0), 9.0);
  EXPECT_DOUBLE_EQ(mvn.covariance()(1, 1), 16.0);
  EXPECT_DOUBLE_EQ(mvn.covariance()(0, 1), -6.0);
}

}  // namespace
}  // namespace corridor::dispersions
