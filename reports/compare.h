#pragma once
// `corridor compare`: how a candidate campaign differs from a baseline one,
// and whether it regressed.
//
// Two kinds of comparison:
//  - rates: for each constraint (heat_rate, dynamic_pressure, normal_load,
//    all) the rate of trials in which it did not hold, and the rate of failed
//    trials (status not 0). Tested with the pooled two-proportion z-test when
//    every expected count of the 2x2 table is at least 5 and with Fisher's
//    exact test otherwise. A higher candidate rate is worse.
//  - distributions: every numeric /trials column both stores have (besides
//    trial_index and status) and the solve-time columns of /cycles
//    (cycles/reference_solve_s, cycles/tracking_solve_s) when both have them.
//    Each gets the two-sample Kolmogorov-Smirnov test (any change of shape)
//    and the Mann-Whitney U test (a shift of location). The Mann-Whitney
//    test decides significance because it has a direction; the KS result is
//    reported for information.
//
// Regression direction per metric (RegressionDirection): margins
// (margin_*) are worse lower; miss_distance_m, peak_*, heat_load_J_m2,
// solver_failures, solver_time_* and the /cycles solve times are worse
// higher; every other metric (final state, errors, wall time, solver call
// counts, iterations) is reported but never a regression.
//
// Significance: the p-values of all gating tests (the five rates and every
// distribution with a direction) are adjusted together with Holm's method,
// so that alpha bounds the chance that a comparison of two campaigns of the
// same guidance reports any regression at all. A test is significant when
// its adjusted p-value is <= alpha; it is a regression when it is
// significant and the shift goes the worse way: for a rate, a higher
// candidate rate; for a distribution, P(candidate > baseline) (the
// Mann-Whitney common-language effect, ties counted half) above 1/2 when
// higher is worse, below 1/2 when higher is better.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "reports/hypothesis.h"
#include "reports/store_reader.h"

namespace corridor::reports {

enum class Direction { kHigherIsBetter, kHigherIsWorse, kNone };

// The regression direction of a metric, named as a /trials column or
// cycles/<name>.
Direction RegressionDirection(const std::string& metric);

// "higher-is-better", "higher-is-worse" or "none".
const char* DirectionName(Direction d);

struct CompareOptions {
  // Family-wise significance level, strictly between 0 and 1.
  double alpha = 0.05;
};

struct RateComparison {
  // violation_heat_rate, ..., violation_all, failed.
  std::string name;
  std::uint64_t baseline_events = 0;
  std::uint64_t baseline_trials = 0;
  std::uint64_t candidate_events = 0;
  std::uint64_t candidate_trials = 0;
  // "two-proportion-z" or "fisher-exact".
  std::string test;
  // statistic, raw p-value and shift (candidate rate - baseline rate).
  TestResult result;
  double p_adjusted = 1.0;
  bool significant = false;
  bool regression = false;
};

struct DistributionComparison {
  std::string metric;
  Direction direction = Direction::kNone;
  std::size_t baseline_count = 0;
  std::size_t candidate_count = 0;
  double baseline_mean = 0.0;
  double candidate_mean = 0.0;
  double baseline_median = 0.0;
  double candidate_median = 0.0;
  // False when a sample has no non-NaN value: nothing below is meaningful.
  bool tested = false;
  TestResult ks;
  TestResult mann_whitney;
  // P(candidate > baseline) + P(equal) / 2, from the Mann-Whitney U.
  double probability_candidate_greater = 0.5;
  // Holm-adjusted Mann-Whitney p-value (equal to the raw one for metrics
  // without a direction, which are not in the family).
  double p_adjusted = 1.0;
  bool significant = false;
  bool regression = false;
};

struct Comparison {
  std::string baseline_path;
  std::string candidate_path;
  double alpha = 0.05;
  std::vector<RateComparison> rates;
  std::vector<DistributionComparison> distributions;
  // Metrics only one of the stores has.
  std::vector<std::string> only_in_baseline;
  std::vector<std::string> only_in_candidate;
  std::size_t regressions = 0;
  // CampaignDifferences(baseline, candidate): what makes the two campaigns
  // different experiments (empty when they differ only by the code that
  // flew them, the seed or the trial count).
  std::vector<std::string> differences;
};

// What differs between the campaigns of two stores, one sentence each: the
// guidance (root attribute guidance and the configuration's guidance: block),
// the mission (mission_yaml) and the dispersions (the configuration's
// dispersions: block, compared as parsed YAML so that comments and layout do
// not count). Stores that do not record one of them are not compared on it.
std::vector<std::string> CampaignDifferences(const Store& baseline, const Store& candidate);

// Compares the stores. Throws InputError when alpha is not strictly between
// 0 and 1 (field --alpha) or a store has no trials.
Comparison CompareStores(const Store& baseline, const Store& candidate,
                         const CompareOptions& options = {});

// Holm's step-down adjustment of p-values: sorted ascending p_(1..m), the
// adjusted value of p_(i) is max over j <= i of min(1, (m - j + 1) p_(j)),
// returned in the input order.
std::vector<double> HolmAdjust(const std::vector<double>& p_values);

nlohmann::json ComparisonJson(const Comparison& comparison);
// A human-readable table of the comparison.
std::string ComparisonText(const Comparison& comparison);

}  // namespace corridor::reports
