#include "dispersions/random_stream.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/common/error.h"
#include "tests/dispersions/reference_data.h"

namespace corridor::dispersions {
namespace {

using testing::ReadReferenceCsv;

std::uint64_t Hex(const std::string& s) { return std::stoull(s, nullptr, 16); }

TEST(Philox4x64, MatchesNumpyBlocks) {
  const auto rows = ReadReferenceCsv("philox4x64_kat.csv");
  ASSERT_GE(rows.size(), 5U);
  for (const auto& row : rows) {
    ASSERT_EQ(row.size(), 10U);
    const PhiloxKey key = {Hex(row[0]), Hex(row[1])};
    const PhiloxCounter counter = {Hex(row[2]), Hex(row[3]), Hex(row[4]), Hex(row[5])};
    const PhiloxCounter out = Philox4x64(counter, key);
    for (std::size_t i = 0; i < 4; ++i) {
      EXPECT_EQ(out[i], Hex(row[6 + i])) << "row starting " << row[0] << " word " << i;
    }
  }
}

TEST(RandomStream, LayoutFollowsTheDocumentedCounter) {
  // The reference rows with key (20260101, 1) and counters (0 | 5, 17, 3, 0)
  // are stream (seed 20260101, trial 17, purpose 1, substream 3), positions
  // 0..3 and 20..23.
  const auto rows = ReadReferenceCsv("philox4x64_kat.csv");
  RandomStream stream(20260101, 17, 1, 3);
  int checked = 0;
  for (const auto& row : rows) {
    if (Hex(row[0]) != 20260101 || Hex(row[1]) != 1) continue;
    const std::uint64_t block = Hex(row[2]);
    for (std::uint64_t i = 0; i < 4; ++i) {
      EXPECT_EQ(stream.BitsAt(4 * block + i), Hex(row[6 + i]));
      ++checked;
    }
  }
  EXPECT_EQ(checked, 8);
  // Sequential access returns the same words as random access.
  for (std::uint64_t p = 0; p < 40; ++p) EXPECT_EQ(stream.NextBits(), stream.BitsAt(p));
}

TEST(RandomStream, StreamsDifferInEveryCoordinate) {
  const std::uint64_t base = RandomStream(1, 2, 3, 4).BitsAt(0);
  EXPECT_NE(base, RandomStream(2, 2, 3, 4).BitsAt(0));
  EXPECT_NE(base, RandomStream(1, 3, 3, 4).BitsAt(0));
  EXPECT_NE(base, RandomStream(1, 2, 4, 4).BitsAt(0));
  EXPECT_NE(base, RandomStream(1, 2, 3, 5).BitsAt(0));
  EXPECT_EQ(base, RandomStream(1, 2, 3, 4).BitsAt(0));
}

TEST(BitsToOpenUnit, NeverReachesZeroOrOne) {
  EXPECT_EQ(BitsToOpenUnit(0), kMinOpenUnit);
  EXPECT_EQ(BitsToOpenUnit(~std::uint64_t{0}), kMaxOpenUnit);
  EXPECT_GT(kMinOpenUnit, 0.0);
  EXPECT_LT(kMaxOpenUnit, 1.0);
  EXPECT_EQ(BitsToOpenUnit(std::uint64_t{1} << 63), 0.5 + 0x1p-53);
  // Symmetric about 1/2: bits and ~bits give u and 1 - u.
  for (const std::uint64_t bits : {0ULL, 12345ULL, 0x8000000000000000ULL, 0xDEADBEEF12345678ULL}) {
    EXPECT_EQ(BitsToOpenUnit(bits) + BitsToOpenUnit(~bits), 1.0);
  }
}

TEST(StandardNormalQuantile, MatchesScipy) {
  for (const auto& row : ReadReferenceCsv("normal_quantile.csv")) {
    const double u = std::stod(row[0]);
    const double expected = std::stod(row[1]);
    EXPECT_NEAR(StandardNormalQuantile(u), expected, 1e-13 * std::max(1.0, std::abs(expected)))
        << "u = " << u;
  }
  EXPECT_THROW(StandardNormalQuantile(0.0), ApiError);
  EXPECT_THROW(StandardNormalQuantile(1.0), ApiError);
  EXPECT_THROW(StandardNormalQuantile(std::nan("")), ApiError);
}

// Kolmogorov-Smirnov statistic of a sample against U(0, 1).
double KsAgainstUniform(std::vector<double> u) {
  std::sort(u.begin(), u.end());
  const double n = static_cast<double>(u.size());
  double d = 0.0;
  for (std::size_t i = 0; i < u.size(); ++i) {
    const double rank = static_cast<double>(i);
    d = std::max({d, (rank + 1.0) / n - u[i], u[i] - rank / n});
  }
  return d;
}

// 1.949 / sqrt(n) is the asymptotic Kolmogorov critical value at level 0.001.
double KsCritical(std::size_t n) { return 1.949 / std::sqrt(static_cast<double>(n)); }

double Correlation(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  double mx = 0.0;
  double my = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    mx += x[i] / n;
    my += y[i] / n;
  }
  double sxy = 0.0;
  double sxx = 0.0;
  double syy = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
    syy += (y[i] - my) * (y[i] - my);
  }
  return sxy / std::sqrt(sxx * syy);
}

TEST(RandomStream, UniformsHaveTheRightMomentsAndDistribution) {
  constexpr std::size_t kN = 200000;
  RandomStream stream(42, 0, stream_purpose::kScalarSample, 0);
  std::vector<double> u(kN);
  double sum = 0.0;
  for (double& x : u) {
    x = stream.NextUniform();
    ASSERT_GT(x, 0.0);
    ASSERT_LT(x, 1.0);
    sum += x;
  }
  const double mean = sum / static_cast<double>(kN);
  double var = 0.0;
  for (const double x : u) var += (x - mean) * (x - mean);
  var /= static_cast<double>(kN - 1);
  // Standard errors: sqrt(1/12 / n) = 6.5e-4 for the mean and
  // sqrt((1/80 - 1/144) / n) = 1.7e-4 for the variance; allow 5 of them.
  EXPECT_NEAR(mean, 0.5, 5 * 6.5e-4);
  EXPECT_NEAR(var, 1.0 / 12.0, 5 * 1.7e-4);
  EXPECT_LT(KsAgainstUniform(u), KsCritical(kN));
}

TEST(RandomStream, AdjacentStreamsAreUncorrelated) {
  // First uniforms of neighbouring trials, substreams, purposes and seeds;
  // the sample correlation of n independent pairs has standard error
  // 1/sqrt(n) = 0.0032 for n = 100000; allow 5 of them.
  constexpr std::size_t kN = 100000;
  std::vector<double> base(kN);
  std::vector<double> next_trial(kN);
  std::vector<double> next_substream(kN);
  std::vector<double> next_purpose(kN);
  std::vector<double> next_seed(kN);
  std::vector<double> next_position(kN);
  for (std::size_t k = 0; k < kN; ++k) {
    base[k] = RandomStream(7, k, 1, 0).UniformAt(0);
    next_trial[k] = RandomStream(7, k + 1, 1, 0).UniformAt(0);
    next_substream[k] = RandomStream(7, k, 1, 1).UniformAt(0);
    next_purpose[k] = RandomStream(7, k, 2, 0).UniformAt(0);
    next_seed[k] = RandomStream(8, k, 1, 0).UniformAt(0);
    next_position[k] = RandomStream(7, k, 1, 0).UniformAt(1);
  }
  const double tolerance = 5.0 / std::sqrt(static_cast<double>(kN));
  EXPECT_NEAR(Correlation(base, next_trial), 0.0, tolerance);
  EXPECT_NEAR(Correlation(base, next_substream), 0.0, tolerance);
  EXPECT_NEAR(Correlation(base, next_purpose), 0.0, tolerance);
  EXPECT_NEAR(Correlation(base, next_seed), 0.0, tolerance);
  EXPECT_NEAR(Correlation(base, next_position), 0.0, tolerance);
  // Across trials the first uniforms are themselves uniform.
  EXPECT_LT(KsAgainstUniform(base), KsCritical(kN));
}

TEST(RandomStream, NormalsHaveStandardMoments) {
  constexpr std::size_t kN = 200000;
  RandomStream stream(99, 3, stream_purpose::kGroup, 1);
  double m1 = 0.0;
  double m2 = 0.0;
  double m4 = 0.0;
  for (std::size_t i = 0; i < kN; ++i) {
    const double z = stream.NextNormal();
    m1 += z;
    m2 += z * z;
    m4 += z * z * z * z;
  }
  const double n = static_cast<double>(kN);
  // Standard errors of the raw moments: 1/sqrt(n) = 0.0022, sqrt(2/n) = 0.0032
  // and sqrt(96/n) = 0.022 (E z^8 - (E z^4)^2 = 105 - 9); 5 of each.
  EXPECT_NEAR(m1 / n, 0.0, 5 * 0.0022);
  EXPECT_NEAR(m2 / n, 1.0, 5 * 0.0032);
  EXPECT_NEAR(m4 / n, 3.0, 5 * 0.022);
}

}  // namespace
}  // namespace corridor::dispersions
