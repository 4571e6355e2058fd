#include "dispersions/sampler.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <vector>

#include "core/common/error.h"
#include "dispersions/random_stream.h"

namespace corridor::dispersions {
namespace {

TEST(SamplingMethod, NamesRoundTrip) {
  for (const SamplingMethod m :
       {SamplingMethod::kPseudoRandom, SamplingMethod::kLatinHypercube, SamplingMethod::kSobol}) {
    EXPECT_EQ(SamplingMethodFromName(SamplingMethodName(m)), m);
  }
  EXPECT_FALSE(SamplingMethodFromName("halton").has_value());
}

TEST(Samplers, AreDeterministicWhateverTheOrder) {
  for (const SamplingMethod m :
       {SamplingMethod::kPseudoRandom, SamplingMethod::kLatinHypercube, SamplingMethod::kSobol}) {
    const auto forward = MakeSampler(m, 2026, 300);
    const auto backward = MakeSampler(m, 2026, 300);
    std::vector<double> first(300 * 4);
    for (std::uint64_t k = 0; k < 300; ++k) {
      for (std::size_t d = 0; d < 4; ++d) first[k * 4 + d] = forward->Uniform(k, d);
    }
    for (std::uint64_t k = 300; k-- > 0;) {
      for (std::size_t d = 4; d-- > 0;) {
        ASSERT_EQ(backward->Uniform(k, d), first[k * 4 + d]) << SamplingMethodName(m);
      }
    }
    // A different seed gives different points.
    EXPECT_NE(MakeSampler(m, 2027, 300)->Uniform(5, 0), first[5 * 4]);
  }
}

TEST(Samplers, StayStrictlyInsideTheUnitInterval) {
  for (const SamplingMethod m :
       {SamplingMethod::kPseudoRandom, SamplingMethod::kLatinHypercube, SamplingMethod::kSobol}) {
    const auto sampler = MakeSampler(m, 1, 2048);
    for (std::uint64_t k = 0; k < 2048; ++k) {
      for (std::size_t d = 0; d < 3; ++d) {
        const double u = sampler->Uniform(k, d);
        ASSERT_GT(u, 0.0);
        ASSERT_LT(u, 1.0);
      }
    }
  }
}

TEST(LatinHypercube, EveryStratumIsUsedOncePerDimension) {
  for (const std::uint64_t n : {std::uint64_t{1}, std::uint64_t{2}, std::uint64_t{997},
                                std::uint64_t{1024}, std::uint64_t{5000}}) {
    const LatinHypercubeSampler lhs(77, n);
    for (std::size_t d = 0; d < 6; ++d) {
      std::vector<int> used(n, 0);
      for (std::uint64_t k = 0; k < n; ++k) {
        const std::uint64_t stratum = lhs.Stratum(k, d);
        ASSERT_LT(stratum, n);
        ++used[stratum];
        const double u = lhs.Uniform(k, d);
        const double width = 1.0 / static_cast<double>(n);
        EXPECT_GE(u, static_cast<double>(stratum) * width - 1e-15);
        EXPECT_LE(u, static_cast<double>(stratum + 1) * width + 1e-15);
      }
      EXPECT_TRUE(std::all_of(used.begin(), used.end(), [](int c) { return c == 1; }))
          << "N = " << n << ", dimension " << d;
    }
  }
}

TEST(LatinHypercube, PermutationsLookIndependent) {
  // Strata of two dimensions (and of two seeds) over N trials: the rank
  // correlation of independent permutations has standard error 1/sqrt(N - 1)
  // = 0.0141 for N = 5000; allow 5 of them. The identity permutation would
  // give 1.
  constexpr std::uint64_t kN = 5000;
  const LatinHypercubeSampler a(3, kN);
  const LatinHypercubeSampler b(4, kN);
  const auto rank_correlation = [&](auto first, auto second) {
    double sum = 0.0;
    const double mean = (static_cast<double>(kN) - 1.0) / 2.0;
    const double var = (static_cast<double>(kN) * static_cast<double>(kN) - 1.0) / 12.0;
    for (std::uint64_t k = 0; k < kN; ++k) {
      sum += (static_cast<double>(first(k)) - mean) * (static_cast<double>(second(k)) - mean);
    }
    return sum / (static_cast<double>(kN) * var);
  };
  const double tolerance = 5.0 / std::sqrt(static_cast<double>(kN - 1));
  EXPECT_NEAR(rank_correlation([&](std::uint64_t k) { return a.Stratum(k, 0); },
                               [&](std::uint64_t k) { return a.Stratum(k, 1); }),
              0.0, tolerance);
  EXPECT_NEAR(rank_correlation([&](std::uint64_t k) { return a.Stratum(k, 0); },
                               [&](std::uint64_t k) { return b.Stratum(k, 0); }),
              0.0, tolerance);
  EXPECT_NEAR(rank_correlation([&](std::uint64_t k) { return k; },
                               [&](std::uint64_t k) { return a.Stratum(k, 2); }),
              0.0, tolerance);
}

TEST(LatinHypercube, RejectsTrialsBeyondThePlan) {
  const LatinHypercubeSampler lhs(1, 10);
  EXPECT_NO_THROW(lhs.Uniform(9, 0));
  EXPECT_THROW(lhs.Uniform(10, 0), ApiError);
  EXPECT_THROW(LatinHypercubeSampler(1, 0), ApiError);
}

TEST(ScrambledSobol, KeepsTheNetPropertyOfTheSequence) {
  // Owen scrambling preserves nets: the first 2^m points put one point in
  // each 2^-m interval of every dimension, and dimensions 1-2 stay a
  // (0, m, 2)-net: one point in each box [i 2^-a, (i+1) 2^-a) x
  // [j 2^-(m-a), (j+1) 2^-(m-a)).
  const ScrambledSobolSampler sobol(123456);
  constexpr int kM = 10;
  constexpr std::uint64_t kN = std::uint64_t{1} << kM;
  for (std::size_t d = 0; d < 20; ++d) {
    std::set<std::uint64_t> cells;
    for (std::uint64_t k = 0; k < kN; ++k) {
      cells.insert(static_cast<std::uint64_t>(sobol.Uniform(k, d) * static_cast<double>(kN)));
    }
    EXPECT_EQ(cells.size(), kN) << "dimension " << d;
  }
  for (int a = 0; a <= kM; ++a) {
    std::set<std::pair<std::uint64_t, std::uint64_t>> boxes;
    for (std::uint64_t k = 0; k < kN; ++k) {
      boxes.insert({static_cast<std::uint64_t>(std::ldexp(sobol.Uniform(k, 0), a)),
                    static_cast<std::uint64_t>(std::ldexp(sobol.Uniform(k, 1), kM - a))});
    }
    EXPECT_EQ(boxes.size(), kN) << "split " << a;
  }
}

TEST(ScrambledSobol, EachPointIsUniformOverSeeds) {
  // Over random seeds, any fixed point of a scrambled sequence is U(0, 1).
  // Kolmogorov-Smirnov at level 0.001: 1.949 / sqrt(n).
  constexpr std::size_t kSeeds = 20000;
  for (const std::uint64_t k : {std::uint64_t{0}, std::uint64_t{5}}) {
    std::vector<double> u;
    for (std::uint64_t s = 0; s < kSeeds; ++s) u.push_back(ScrambledSobolSampler(s).Uniform(k, 3));
    std::sort(u.begin(), u.end());
    double ks = 0.0;
    const double n = static_cast<double>(kSeeds);
    for (std::size_t i = 0; i < u.size(); ++i) {
      ks = std::max(
          {ks, (static_cast<double>(i) + 1.0) / n - u[i], u[i] - static_cast<double>(i) / n});
    }
    EXPECT_LT(ks, 1.949 / std::sqrt(n)) << "point " << k;
  }
}

// A smooth integrand on [0, 1]^5, exp(0.5 sum u_d), with integral
// ((e^0.5 - 1) / 0.5)^5.
double SmoothIntegrand(const UnitSampler& sampler, std::uint64_t k) {
  double sum = 0.0;
  for (std::size_t d = 0; d < 5; ++d) sum += sampler.Uniform(k, d);
  return std::exp(0.5 * sum);
}

const double kSmoothIntegral = std::pow((std::exp(0.5) - 1.0) / 0.5, 5);

double RmsIntegrationError(SamplingMethod method, std::uint64_t n, int replicates) {
  double sum2 = 0.0;
  for (int r = 0; r < replicates; ++r) {
    const auto sampler = MakeSampler(method, 1000 + static_cast<std::uint64_t>(r), n);
    double estimate = 0.0;
    for (std::uint64_t k = 0; k < n; ++k) estimate += SmoothIntegrand(*sampler, k);
    estimate /= static_cast<double>(n);
    sum2 += (estimate - kSmoothIntegral) * (estimate - kSmoothIntegral);
  }
  return std::sqrt(sum2 / replicates);
}

TEST(Samplers, ScrambledSobolIntegratesFarBetterThanPseudoRandom) {
  // Var f = (e - 1)^5 - ((e^0.5 - 1) / 0.5)^10 = 1.46, so pseudo-random
  // sampling with N = 1024 has RMS error sqrt(1.46 / 1024) = 0.038; scrambled
  // Sobol on a smooth integrand converges near N^-1.5 and should be two orders
  // of magnitude below (scipy's scrambled Sobol gives 2.4e-4 here). The Latin
  // hypercube removes the additive part of the variance, most of it for this
  // integrand, so it also beats pseudo-random sampling.
  constexpr std::uint64_t kN = 1024;
  constexpr int kReplicates = 16;
  const double pseudo = RmsIntegrationError(SamplingMethod::kPseudoRandom, kN, kReplicates);
  const double lhs = RmsIntegrationError(SamplingMethod::kLatinHypercube, kN, kReplicates);
  const double sobol = RmsIntegrationError(SamplingMethod::kSobol, kN, kReplicates);
  // The RMS of 16 replicates lies within a factor 0.5..1.6 of the true RMS
  // except with probability below 0.1 % (16 RMS^2 / sigma^2 is chi-square with
  // 16 degrees of freedom); the seeds are fixed, so the outcome is too.
  EXPECT_GT(pseudo, 0.019);
  EXPECT_LT(pseudo, 0.061);
  EXPECT_LT(lhs, pseudo);
  EXPECT_LT(sobol, 0.02 * pseudo) << "sobol " << sobol << " pseudo " << pseudo;
}

}  // namespace
}  // namespace corridor::dispersions
