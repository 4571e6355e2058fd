#pragma once
// Exact (Clopper-Pearson) confidence bounds on a success probability, and the
// number of Monte Carlo trials needed to demonstrate one.
//
// A campaign of n trials in which a constraint held in k of them is treated
// as k successes in n independent Bernoulli trials. Every bound below is the
// Clopper-Pearson bound, written with quantiles of the Beta distribution
// (Boost.Math ibeta_inv / ibetac_inv):
//
//   two-sided interval at confidence c:
//     lower = BetaQuantile((1 - c) / 2;  k, n - k + 1)   (0 when k = 0)
//     upper = BetaQuantile(1 - (1 - c) / 2;  k + 1, n - k)   (1 when k = n)
//   one-sided lower bound at confidence c:
//     lower = BetaQuantile(1 - c;  k, n - k + 1)   (0 when k = 0)
//   one-sided upper bound at confidence c:
//     upper = BetaQuantile(c;  k + 1, n - k)   (1 when k = n)
//
// The two-sided interval is what reports print (architecture.md, "Report
// numbers": lower/upper are exact two-sided bounds). Gates of the form
// "P(held) >= p with confidence c" use the one-sided lower bound: the true
// probability is below it with probability at most 1 - c. The one-sided lower
// bound at c equals the two-sided lower bound at 2c - 1, so a 95 % gate is
// less strict than the lower end of a 95 % two-sided interval.
//
// The bounds throw corridor::ApiError when trials is 0 or successes exceed
// trials; every function throws it when a confidence or target probability is
// not strictly between 0 and 1.

#include <cstdint>

namespace corridor::reports {

// A closed interval [lower, upper] for a probability.
struct Interval {
  double lower = 0.0;
  double upper = 1.0;
};

// The exact two-sided Clopper-Pearson interval for successes out of trials:
// each side excludes at most (1 - confidence) / 2 of probability.
Interval ClopperPearson(std::uint64_t successes, std::uint64_t trials, double confidence = 0.95);

// The exact one-sided Clopper-Pearson lower bound: the success probability is
// >= this value with the given confidence. This is the bound gates check.
double ClopperPearsonLower(std::uint64_t successes, std::uint64_t trials, double confidence = 0.95);

// The exact one-sided Clopper-Pearson upper bound: the success probability is
// <= this value with the given confidence (for example a bound on a
// violation rate when the successes counted are violations).
double ClopperPearsonUpper(std::uint64_t successes, std::uint64_t trials, double confidence = 0.95);

// The smallest number of trials n such that observing at most failures
// failures in n trials gives a one-sided lower bound (ClopperPearsonLower
// of n - failures successes in n trials, at confidence) >= target. With no
// failures this is ceil(ln(1 - confidence) / ln(target)), the "success run"
// formula. Throws ApiError if target or confidence is not strictly between 0
// and 1, or if the answer would exceed 2^53 trials.
std::uint64_t DemonstrationTrials(double target, double confidence = 0.95,
                                  std::uint64_t failures = 0);

// How many more trials a campaign needs, after trials trials with failures
// failures so far, for the gate "one-sided lower bound at confidence >=
// target" to pass, assuming every further trial succeeds: 0 when it passes
// already, and DemonstrationTrials(target, confidence, failures) - trials
// otherwise. trials may be 0. If a further trial fails, ask again with the new
// counts. Throws as DemonstrationTrials, and also when failures > trials.
std::uint64_t AdditionalTrials(std::uint64_t trials, std::uint64_t failures, double target,
                               double confidence = 0.95);

}  // namespace corridor::reports
