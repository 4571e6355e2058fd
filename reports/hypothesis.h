#pragma once
// Hypothesis tests that compare a candidate campaign with a baseline one:
// violation rates (two-proportion z-test, Fisher's exact test) and the
// distributions of a metric (two-sample Kolmogorov-Smirnov, Mann-Whitney U).
//
// Every test is two-sided and returns its statistic, its p-value and an
// estimate of the shift from baseline to candidate (candidate minus
// baseline). Each function documents the scipy call it reproduces; the
// reference data in tests/reports/data was produced with those calls
// (scipy 1.10). Calls that break a documented precondition throw
// corridor::ApiError.

#include <cstddef>
#include <cstdint>
#include <span>

namespace corridor::reports {

struct TestResult {
  double statistic = 0.0;
  double p_value = 1.0;
  double shift = 0.0;
};

// Rate tests take, for each campaign, the number of trials with the event
// (for example a violated constraint) and the number of trials. Both throw
// ApiError if a campaign has no trials or more events than trials. shift is
// the difference in rates, candidate_events / candidate_trials -
// baseline_events / baseline_trials.

// Pooled two-proportion z-test. statistic is z = (p_c - p_b) / sqrt(p (1 - p)
// (1 / n_b + 1 / n_c)) with p the pooled rate, and p_value = 2 (1 - Phi(|z|)).
// This is the test scipy.stats.chi2_contingency(table, correction=False) runs
// (its statistic is z^2, its p-value the same) for
// table = [[candidate_events, candidate_trials - candidate_events],
//          [baseline_events, baseline_trials - baseline_events]].
// When the pooled rate is 0 or 1 the campaigns cannot differ: z = 0, p = 1.
// The normal approximation wants every expected count of that table >= 5;
// use FisherExactTest below otherwise.
TestResult TwoProportionZTest(std::uint64_t baseline_events, std::uint64_t baseline_trials,
                              std::uint64_t candidate_events, std::uint64_t candidate_trials);

// Fisher's exact test on the same table, as
// scipy.stats.fisher_exact(table, alternative="two-sided"). statistic is the
// sample odds ratio of the candidate against the baseline, table[0][0] *
// table[1][1] / (table[0][1] * table[1][0]): NaN when a row or column of the
// table sums to 0, infinite when only the denominator is 0. The p-value sums
// the hypergeometric probabilities (Boost.Math) of all tables with the same
// margins that are no more probable than the observed one, with a relative
// tolerance of 1e-7 for ties (scipy uses 1e-14; the two agree except for
// tables whose probabilities differ by less than 1e-7 relative). The two
// campaigns together may have at most 2^30 - 1 trials, because Boost's
// hypergeometric distribution counts in 32-bit integers.
TestResult FisherExactTest(std::uint64_t baseline_events, std::uint64_t baseline_trials,
                           std::uint64_t candidate_events, std::uint64_t candidate_trials);

// Sample tests drop NaNs from each sample and throw ApiError if either sample
// has no other value. shift is Median(candidate) - Median(baseline).

// How KsTwoSample computes its p-value.
enum class KsMethod {
  // exact when both samples have at most kKsExactMaxSize values, asymptotic
  // otherwise: the same rule as scipy.stats.ks_2samp's default
  // method="auto", and equal to it whenever exact is chosen.
  automatic,
  // The exact null probability P(D >= observed D) for continuous data, as
  // scipy.stats.ks_2samp(baseline, candidate, method="exact"). It follows
  // the random lattice path of the two empirical CDFs and sums the
  // probability of every path that reaches the observed distance, at a cost
  // of about 2 D n_b n_c steps (some 0.5 s for 10^4 against 10^4 - 1 values
  // at D = 0.7). Equal sample sizes with D sqrt(n / 2) >= 1 use the exact
  // reflection-principle sum instead, which costs well under 1 ms. Throws
  // ApiError when n_b n_c > 10^10.
  exact,
  // The limiting Kolmogorov distribution: Q(z) = 2 sum_{k>=1} (-1)^(k-1)
  // exp(-2 k^2 z^2) at z = D sqrt(n_b n_c / (n_b + n_c)), which is
  // scipy.stats.kstwobign.sf(z). Note that scipy 1.10's
  // ks_2samp(method="asymp") evaluates scipy.stats.kstwo.sf(D, round(n_b n_c
  // / (n_b + n_c))) instead, a finite-sample correction of this limit; the
  // limit is larger (more conservative), by about 12 % at 200 against 300
  // values and 1 % at 1000 against 800.
  asymptotic,
};

// The largest sample size for which KsMethod::automatic computes the exact
// p-value (scipy's MAX_AUTO_N).
inline constexpr std::size_t kKsExactMaxSize = 10000;

// Two-sample Kolmogorov-Smirnov test. statistic is D = max |F_b(x) - F_c(x)|
// over the pooled values, identical to scipy.stats.ks_2samp(baseline,
// candidate).statistic; the p-value is computed as method says. Ties in the
// data are allowed in D, but both p-values assume continuous data, as
// scipy's do.
TestResult KsTwoSample(std::span<const double> baseline, std::span<const double> candidate,
                       KsMethod method = KsMethod::automatic);

// Mann-Whitney U test with the normal approximation, tie correction and
// continuity correction, as scipy.stats.mannwhitneyu(baseline, candidate,
// alternative="two-sided", method="asymptotic", use_continuity=True).
// statistic is U of the baseline, R_b - n_b (n_b + 1) / 2 with R_b the sum of
// the baseline's average ranks in the pooled sample. With U' = max(U, n_b n_c
// - U), z = (U' - n_b n_c / 2 - 1/2) / sigma, sigma^2 = n_b n_c / 12 ((N + 1)
// - sum(t^3 - t) / (N (N - 1))) over tie groups of size t, N = n_b + n_c, and
// p_value = min(1, 2 (1 - Phi(z))); p_value is 1 when every value is tied.
TestResult MannWhitneyU(std::span<const double> baseline, std::span<const double> candidate);

}  // namespace corridor::reports
