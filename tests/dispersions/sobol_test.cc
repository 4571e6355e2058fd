#include "dispersions/sobol.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numeric>
#include <set>
#include <string>
#include <vector>

#include "core/common/error.h"
#include "tests/dispersions/reference_data.h"

namespace corridor::dispersions {
namespace {

using testing::ReadReferenceCsv;

TEST(SobolSequence, FirstTwoDimensionsMatchScipy) {
  const SobolSequence& sobol = SobolSequence::Instance();
  const auto rows = ReadReferenceCsv("sobol_unscrambled.csv");
  ASSERT_EQ(rows.size(), 64U);
  for (const auto& row : rows) {
    const std::uint64_t k = std::stoull(row[0]);
    EXPECT_EQ(sobol.Point(k, 0), std::stod(row[1])) << "point " << k;
    EXPECT_EQ(sobol.Point(k, 1), std::stod(row[2])) << "point " << k;
  }
  // The textbook opening of dimension 1: 0, 1/2, 3/4, 1/4, 3/8, 7/8, 5/8, 1/8.
  const std::vector<double> expected = {0, 0.5, 0.75, 0.25, 0.375, 0.875, 0.625, 0.125};
  for (std::size_t k = 0; k < expected.size(); ++k) EXPECT_EQ(sobol.Point(k, 0), expected[k]);
}

TEST(SobolSequence, PolynomialsArePrimitiveInTheStandardOrder) {
  const SobolSequence& sobol = SobolSequence::Instance();
  // The primitive polynomials of degree <= 4, as tabulated in the literature:
  // x+1, x^2+x+1, x^3+x+1, x^3+x^2+1, x^4+x+1, x^4+x^3+1.
  const std::vector<std::uint32_t> expected = {0x3, 0x7, 0xB, 0xD, 0x13, 0x19};
  for (std::size_t i = 0; i < expected.size(); ++i) EXPECT_EQ(sobol.Polynomial(i + 1), expected[i]);
  // Number per degree s must be phi(2^s - 1) / s (Euler's totient).
  std::map<int, int> per_degree;
  for (std::size_t d = 1; d < SobolSequence::kMaxDimensions; ++d) {
    int degree = 0;
    while ((sobol.Polynomial(d) >> (degree + 1)) != 0) ++degree;
    ++per_degree[degree];
  }
  for (int s = 1; s <= 12; ++s) {
    const std::uint64_t n = (std::uint64_t{1} << s) - 1;
    std::uint64_t phi = 0;
    for (std::uint64_t k = 1; k <= n; ++k) phi += std::gcd(k, n) == 1 ? 1U : 0U;
    EXPECT_EQ(static_cast<std::uint64_t>(per_degree[s]), phi / static_cast<std::uint64_t>(s))
        << "degree " << s;
  }
}

TEST(SobolSequence, DirectionNumbersAreValid) {
  // v_i = m_i / 2^i with m_i odd and below 2^i: bit 32 - i is set and nothing
  // below it.
  const SobolSequence& sobol = SobolSequence::Instance();
  for (std::size_t d = 0; d < SobolSequence::kMaxDimensions; ++d) {
    const auto& v = sobol.DirectionNumbers(d);
    for (int i = 1; i <= 32; ++i) {
      const std::uint32_t m = v[static_cast<std::size_t>(i - 1)] >> (32 - i);
      ASSERT_EQ(m & 1U, 1U) << "dimension " << d << " i " << i;
      ASSERT_EQ(static_cast<std::uint32_t>(m << (32 - i)), v[static_cast<std::size_t>(i - 1)]);
    }
  }
}

TEST(SobolSequence, EveryDimensionIsStratifiedAtPowersOfTwo) {
  // Any 2^m consecutive points starting at a multiple of 2^m fill the 2^m
  // dyadic intervals once each (a (0, m, 1)-net), in every dimension.
  const SobolSequence& sobol = SobolSequence::Instance();
  constexpr int kM = 9;
  constexpr std::uint64_t kN = std::uint64_t{1} << kM;
  for (std::size_t d = 0; d < 200; ++d) {
    for (const std::uint64_t start : {std::uint64_t{0}, 3 * kN}) {
      std::set<std::uint32_t> cells;
      for (std::uint64_t k = start; k < start + kN; ++k) {
        cells.insert(sobol.PointBits(k, d) >> (32 - kM));
      }
      ASSERT_EQ(cells.size(), kN) << "dimension " << d;
    }
  }
}

// t-value of the first 2^m points of two dimensions by counting points in
// every elementary box of volume 2^(t - m).
int BruteForceTValue(std::size_t a, std::size_t b, int m) {
  const SobolSequence& sobol = SobolSequence::Instance();
  const std::uint64_t n = std::uint64_t{1} << m;
  for (int t = 0; t <= m; ++t) {
    bool net = true;
    for (int k1 = 0; k1 <= m - t && net; ++k1) {
      const int k2 = m - t - k1;
      std::map<std::uint64_t, int> counts;
      for (std::uint64_t k = 0; k < n; ++k) {
        const std::uint64_t x = k1 == 0 ? 0 : sobol.PointBits(k, a) >> (32 - k1);
        const std::uint64_t y = k2 == 0 ? 0 : sobol.PointBits(k, b) >> (32 - k2);
        ++counts[(x << 32) | y];
      }
      const std::uint64_t boxes = std::uint64_t{1} << (k1 + k2);
      net = counts.size() == boxes;
      for (const auto& [box, count] : counts) net = net && count == (1 << t);
    }
    if (net) return t;
  }
  return m;
}

TEST(SobolSequence, PairTValueAgreesWithCounting) {
  EXPECT_EQ(SobolPairTValue(0, 1, 8), 0);  // dimensions 1-2 are a (0, m, 2)-net
  EXPECT_EQ(BruteForceTValue(0, 1, 8), 0);
  for (const auto& [a, b] : std::vector<std::pair<std::size_t, std::size_t>>{
           {0, 2}, {1, 2}, {2, 5}, {3, 7}, {6, 20}, {10, 40}, {5, 100}}) {
    for (const int m : {6, 8}) {
      EXPECT_EQ(SobolPairTValue(a, b, m), BruteForceTValue(a, b, m)) << a << "," << b << " m " << m;
    }
  }
}

TEST(SobolSequence, RejectsOutOfRange) {
  const SobolSequence& sobol = SobolSequence::Instance();
  EXPECT_THROW(sobol.PointBits(0, SobolSequence::kMaxDimensions), ApiError);
  EXPECT_THROW(sobol.PointBits(SobolSequence::kMaxPoints, 0), ApiError);
  EXPECT_NO_THROW(sobol.PointBits(SobolSequence::kMaxPoints - 1, 0));
}

}  // namespace
}  // namespace corridor::dispersions
