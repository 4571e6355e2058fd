#pragma once
// Pass/fail criteria for `corridor check`: reading a criteria YAML file,
// evaluating it on a store, and writing the results as JUnit XML.
//
// A criteria file (reports/README.md and configs/criteria/ have examples):
//
//   confidence: 0.95                  # optional default for probability criteria
//   criteria:
//     - name: heat rate held            # optional; a name is made up otherwise
//       constraint: heat_rate           # heat_rate, dynamic_pressure, normal_load, all
//       probability_at_least: 0.9973    # one-sided Clopper-Pearson lower bound >= this
//       confidence: 0.95                # optional, overrides the file's default
//     - metric: miss_distance_m         # a /trials column, inputs/<name> or cycles/<name>
//       statistic: p99.865              # mean std min max sum count nonzero pN
//       at_most: 5000                   # and/or at_least; both inclusive
//
// A probability criterion measures the one-sided Clopper-Pearson lower bound,
// at its confidence, of the probability that the constraint holds (a failed
// trial does not hold; see reports/report.h) and passes when that bound is at
// least probability_at_least. A statistic criterion measures the statistic of
// the metric's non-NaN values (pN is the N-th percentile, numpy's linear
// rule; sum and nonzero give 0 for no values, the others NaN) and passes
// when the value is within the bounds; a NaN measurement, and a statistic
// over no values (whatever it measures), never passes.
//
// Every mistake in a criteria file, and a metric the store does not have,
// throws InputError naming the file, the line and the field.

#include <cstddef>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "reports/store_reader.h"

namespace corridor::reports {

struct Criterion {
  std::string name;
  // 1-based line of the criterion in its file (0 when unknown).
  int line = 0;
  enum class Kind { kProbability, kStatistic } kind = Kind::kStatistic;
  // Probability criteria.
  std::string constraint;
  double probability_at_least = 0.0;
  double confidence = 0.95;
  // Statistic criteria.
  std::string metric;
  std::string statistic;  // as written, e.g. "p99.865"
  std::optional<double> at_most;
  std::optional<double> at_least;
};

struct Criteria {
  std::string source;
  std::vector<Criterion> items;
};

// Reads and validates a criteria file / text.
Criteria LoadCriteria(const std::string& path);
Criteria ParseCriteria(const std::string& text, const std::string& source);

struct CriterionResult {
  Criterion criterion;
  double measured = 0.0;
  bool passed = false;
  // "lower bound >= 0.9973 (one-sided Clopper-Pearson, 95 % confidence)",
  // "<= 5000", "in [0, 10]".
  std::string bound;
  // One sentence: what was measured, on how many values, and the verdict.
  std::string message;
};

// Evaluates every criterion on the store. Throws InputError (at the
// criterion's line, field metric) when the store lacks the metric, and for a
// constraint when the store has no trials.
std::vector<CriterionResult> EvaluateCriteria(const Criteria& criteria, const Store& store);

// Writes a JUnit XML document: one <testsuite> named after the criteria file
// with one <testcase> per criterion, whose <failure> (when it failed) and
// <system-out> give the measured value and the bound. time_s is the time the
// check took.
void WriteJunit(std::ostream& out, const Criteria& criteria, const Store& store,
                const std::vector<CriterionResult>& results, double time_s);

// Escapes text for XML content and attribute values: HtmlEscape() (the
// apostrophe as &#39;), with the control characters XML 1.0 forbids (all
// below 0x20 but tab, LF and CR) replaced by spaces.
std::string XmlEscape(const std::string& text);

}  // namespace corridor::reports
