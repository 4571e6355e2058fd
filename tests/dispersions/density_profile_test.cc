#include "dispersions/density_profile.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/common/error.h"

namespace corridor::dispersions {
namespace {

DensityProfileSettings Settings(double sigma_bottom, double sigma_top, double length_km) {
  DensityProfileSettings s;
  s.sigma_bottom = sigma_bottom;
  s.sigma_top = sigma_top;
  s.correlation_length_m = 1000.0 * length_km;
  return s;
}

TEST(DensityProfileModel, GridCoversTheSpan) {
  const DensityProfileModel model(Settings(0.1, 0.1, 10.0));
  EXPECT_EQ(model.grid_points(), 131U);
  const DensityProfile p = model.Sample(0.0, 1, 0);
  ASSERT_EQ(p.altitude_m.size(), 131U);
  ASSERT_EQ(p.multiplier.size(), 131U);
  EXPECT_EQ(p.altitude_m.front(), 0.0);
  EXPECT_EQ(p.altitude_m[57], 57000.0);
  EXPECT_EQ(p.altitude_m.back(), 130000.0);
}

TEST(DensityProfileModel, FollowsTheExactRecurrence) {
  // With w = 0 the process decays deterministically: X_i = exp(-i dh / L) X_0.
  DensityProfileSettings s = Settings(0.1, 0.1, 8.0);
  s.max_altitude_m = 20000.0;
  const DensityProfileModel model(s);
  std::vector<double> normals(model.grid_points(), 0.0);
  normals[0] = 1.5;
  const DensityProfile p = model.FromNormals(0.02, normals);
  for (std::size_t i = 0; i < p.multiplier.size(); ++i) {
    const double x = 1.5 * std::exp(-static_cast<double>(i) / 8.0);
    EXPECT_NEAR(p.multiplier[i], 1.02 + 0.1 * x, 1e-14) << i;
  }
  // A single innovation enters with weight sqrt(1 - exp(-2 dh / L)).
  normals.assign(model.grid_points(), 0.0);
  normals[3] = 1.0;
  const DensityProfile q = model.FromNormals(0.0, normals);
  EXPECT_NEAR(q.multiplier[2], 1.0, 1e-15);
  EXPECT_NEAR(q.multiplier[3], 1.0 + 0.1 * std::sqrt(1.0 - std::exp(-2.0 / 8.0)), 1e-14);
  EXPECT_NEAR(q.multiplier[5],
              1.0 + 0.1 * std::sqrt(1.0 - std::exp(-2.0 / 8.0)) * std::exp(-2.0 / 8.0), 1e-14);
}

TEST(DensityProfileModel, HasTheGaussMarkovStatistics) {
  // M independent profiles; at fixed altitudes the multiplier has mean
  // 1 + bias, variance sigma^2 and lag-d correlation exp(-d / L). Standard
  // errors: sigma / sqrt(M) for the mean, sigma^2 sqrt(2 / M) for the
  // variance and (1 - rho^2) / sqrt(M) for a correlation; 5 of each.
  constexpr std::size_t kM = 20000;
  constexpr double kSigma = 0.1;
  constexpr double kBias = 0.02;
  constexpr double kLengthKm = 10.0;
  const DensityProfileModel model(Settings(kSigma, kSigma, kLengthKm));
  const std::size_t base = 40;
  const std::vector<std::size_t> lags = {1, 5, 10, 30};
  std::vector<double> x0(kM);
  std::vector<std::vector<double>> xl(lags.size(), std::vector<double>(kM));
  for (std::size_t t = 0; t < kM; ++t) {
    const DensityProfile p = model.Sample(kBias, 2026, t);
    x0[t] = p.multiplier[base];
    for (std::size_t j = 0; j < lags.size(); ++j) xl[j][t] = p.multiplier[base + lags[j]];
  }
  const double m = static_cast<double>(kM);
  double mean = 0.0;
  for (const double v : x0) mean += v / m;
  double var = 0.0;
  for (const double v : x0) var += (v - mean) * (v - mean) / (m - 1.0);
  EXPECT_NEAR(mean, 1.0 + kBias, 5 * kSigma / std::sqrt(m));
  EXPECT_NEAR(var, kSigma * kSigma, 5 * kSigma * kSigma * std::sqrt(2.0 / m));
  for (std::size_t j = 0; j < lags.size(); ++j) {
    double my = 0.0;
    for (const double v : xl[j]) my += v / m;
    double sxy = 0.0;
    double syy = 0.0;
    for (std::size_t t = 0; t < kM; ++t) {
      sxy += (x0[t] - mean) * (xl[j][t] - my);
      syy += (xl[j][t] - my) * (xl[j][t] - my);
    }
    const double rho = sxy / std::sqrt(var * (m - 1.0) * syy);
    const double expected = std::exp(-static_cast<double>(lags[j]) / kLengthKm);
    EXPECT_NEAR(rho, expected, 5 * (1.0 - expected * expected) / std::sqrt(m) + 1e-3)
        << "lag " << lags[j] << " km";
  }
}

TEST(DensityProfileModel, SigmaVariesLinearlyWithAltitude) {
  constexpr std::size_t kM = 20000;
  const DensityProfileModel model(Settings(0.02, 0.12, 5.0));
  EXPECT_DOUBLE_EQ(model.Sigma(0.0), 0.02);
  EXPECT_DOUBLE_EQ(model.Sigma(65000.0), 0.07);
  EXPECT_DOUBLE_EQ(model.Sigma(130000.0), 0.12);
  const std::vector<std::size_t> points = {0, 65, 130};
  std::vector<double> sum(3, 0.0);
  std::vector<double> sum2(3, 0.0);
  for (std::size_t t = 0; t < kM; ++t) {
    const DensityProfile p = model.Sample(0.0, 9, t);
    for (std::size_t j = 0; j < 3; ++j) {
      sum[j] += p.multiplier[points[j]] - 1.0;
      sum2[j] += (p.multiplier[points[j]] - 1.0) * (p.multiplier[points[j]] - 1.0);
    }
  }
  const double m = static_cast<double>(kM);
  for (std::size_t j = 0; j < 3; ++j) {
    const double sigma = model.Sigma(1000.0 * static_cast<double>(points[j]));
    const double var = sum2[j] / m - (sum[j] / m) * (sum[j] / m);
    EXPECT_NEAR(var, sigma * sigma, 5 * sigma * sigma * std::sqrt(2.0 / m)) << points[j];
  }
}

TEST(DensityProfileModel, ClipsAtTheFloor) {
  DensityProfileSettings s = Settings(0.8, 0.8, 20.0);
  s.floor = 0.05;
  const DensityProfileModel model(s);
  std::size_t clipped = 0;
  for (std::uint64_t t = 0; t < 50; ++t) {
    const DensityProfile p = model.Sample(0.0, 3, t);
    std::size_t at_floor = 0;
    for (const double v : p.multiplier) {
      EXPECT_GE(v, 0.05);
      at_floor += v == 0.05 ? 1 : 0;
    }
    EXPECT_EQ(at_floor, p.clipped_points);
    clipped += p.clipped_points;
  }
  // P(1 + 0.8 X < 0.05) = Phi(-1.1875) = 0.12: thousands of the 6550 points.
  EXPECT_GT(clipped, 300U);
}

TEST(DensityProfile, InterpolatesLinearlyAndHoldsTheEnds) {
  DensityProfile p;
  p.altitude_m = {0.0, 1000.0, 2000.0};
  p.multiplier = {1.0, 1.2, 0.9};
  EXPECT_DOUBLE_EQ(p.MultiplierAt(500.0), 1.1);
  EXPECT_DOUBLE_EQ(p.MultiplierAt(1000.0), 1.2);
  EXPECT_DOUBLE_EQ(p.MultiplierAt(1750.0), 0.975);
  EXPECT_DOUBLE_EQ(p.MultiplierAt(-10.0), 1.0);
  EXPECT_DOUBLE_EQ(p.MultiplierAt(5000.0), 0.9);
  EXPECT_DOUBLE_EQ(DensityProfile{}.MultiplierAt(100.0), 1.0);
}

TEST(DensityProfileModel, RejectsBadSettings) {
  DensityProfileSettings s = Settings(0.1, 0.1, 10.0);
  s.step_m = 700.0;  // 130 km is not a whole number of steps
  EXPECT_THROW(DensityProfileModel{s}, ApiError);
  s = Settings(0.1, 0.1, 0.0);
  EXPECT_THROW(DensityProfileModel{s}, ApiError);
  s = Settings(-0.1, 0.1, 10.0);
  EXPECT_THROW(DensityProfileModel{s}, ApiError);
  s = Settings(0.1, 0.1, 10.0);
  s.floor = 0.0;
  EXPECT_THROW(DensityProfileModel{s}, ApiError);
  const DensityProfileModel ok(Settings(0.1, 0.1, 10.0));
  EXPECT_THROW(ok.FromNormals(0.0, std::vector<double>(5, 0.0)), ApiError);
}

}  // namespace
}  // namespace corridor::dispersions
