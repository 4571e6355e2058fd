#pragma once
// Sequential stopping of a campaign: `corridor run --stop-when-decided
// CRITERIA.yaml` ends a campaign as soon as its probability criteria are
// decided, with an error rate that holds however often the campaign looks.
//
// Method: a beta-binomial mixture confidence sequence (Robbins 1970; Howard,
// Ramdas, McAuliffe and Sekhon 2021). For a criterion "P(held) >= t at
// confidence c" let alpha = 1 - c, and after n trials with k held let
//
//   M_n(p) = [B(a + k, b + n - k) / B(a, b)] / [p^k (1 - p)^(n - k)],
//
// the likelihood of the data under the Beta(a, b) mixture over the
// likelihood under p. For the true p, M_n(p) is a non-negative martingale
// with M_0 = 1, so by Ville's inequality P(M_n(p) >= 1/alpha for some n) <=
// alpha. The confidence sequence {p : M_n(p) < 1/alpha} therefore covers the
// true p at every n at once with probability >= 1 - alpha. A criterion is
// decided, and stays decided, the first time the sequence excludes t:
//
//   holds  when k / n > t and M_n(t) >= 1/alpha (the sequence lies above t),
//   fails  when k / n < t and M_n(t) >= 1/alpha (the sequence lies below t).
//
// Guarantee: whatever the stopping time, the probability that a criterion is
// ever decided wrongly (holds when p < t, fails when p > t) is at most alpha;
// at p = t the probability of deciding at all is at most alpha. For several
// criteria the probability of any wrong decision is at most the sum of their
// alphas (Bonferroni). tests/reports/sequential_test.cc measures it by
// simulation.
//
// The prior Beta(a, b) is fixed before the data, so any choice keeps the
// guarantee; it only moves where the decisions come. The default puts weight
// 2 at the target, a = 2 t and b = 2 (1 - t): a campaign in which every
// trial holds then demonstrates t = 0.9973 at 95 % after 1122 trials (the
// fixed-size Clopper-Pearson test needs 1109), and a clear violation (p =
// 0.5) is decided within a few trials.
//
// Statistic criteria (percentiles, means) are not decided sequentially: they
// are evaluated by `corridor check` on whatever the campaign stored.

#include <cstdint>
#include <string>
#include <vector>

#include "reports/confidence.h"
#include "reports/criteria.h"

namespace corridor::reports {

// ln M_n(p) above, computed with lgamma. Throws ApiError unless 0 < p < 1,
// held <= trials and a, b > 0.
double LogMixtureMartingale(std::uint64_t held, std::uint64_t trials, double p, double a, double b);

// The confidence sequence's interval {p : M_n(p) < 1/alpha} after trials
// trials with held held, by bisection to 1e-12 (the set is an interval that
// contains held / trials). Throws ApiError as LogMixtureMartingale and
// unless 0 < alpha < 1.
Interval MixtureConfidenceInterval(std::uint64_t held, std::uint64_t trials, double alpha, double a,
                                   double b);

enum class SequentialDecision { undecided, holds, fails };

const char* ToString(SequentialDecision decision);

// One probability criterion followed trial by trial.
class SequentialCriterion {
 public:
  // target and alpha strictly between 0 and 1; prior_weight > 0 gives the
  // prior Beta(prior_weight t, prior_weight (1 - t)). Throws ApiError
  // otherwise.
  SequentialCriterion(std::string name, std::string constraint, double target, double alpha,
                      double prior_weight = 2.0);

  // Adds one trial; once decided, further trials are counted but do not
  // change the decision. Returns the decision after this trial.
  SequentialDecision Add(bool held);

  const std::string& name() const { return name_; }
  const std::string& constraint() const { return constraint_; }
  double target() const { return target_; }
  double alpha() const { return alpha_; }
  double prior_a() const { return a_; }
  double prior_b() const { return b_; }
  std::uint64_t trials() const { return trials_; }
  std::uint64_t held() const { return held_; }
  SequentialDecision decision() const { return decision_; }
  // The trial count at which the decision was reached (0 while undecided).
  std::uint64_t decided_at() const { return decided_at_; }
  // ln M_n(target) after the trials added so far (kept incrementally).
  double log_evidence() const { return log_m_; }

 private:
  std::string name_;
  std::string constraint_;
  double target_;
  double alpha_;
  double a_;
  double b_;
  double threshold_;  // ln(1 / alpha)
  std::uint64_t trials_ = 0;
  std::uint64_t held_ = 0;
  double log_m_ = 0.0;
  SequentialDecision decision_ = SequentialDecision::undecided;
  std::uint64_t decided_at_ = 0;
};

// The probability criteria of a criteria file followed together. The gate is
// decided when one criterion is decided to fail (the gate fails whatever the
// rest show) or when every criterion is decided to hold.
class SequentialStop {
 public:
  // Takes the probability criteria of `criteria`, each at alpha = 1 -
  // its confidence. Throws InputError (field criteria) when the file has no
  // probability criterion.
  explicit SequentialStop(const Criteria& criteria, double prior_weight = 2.0);

  // Adds one trial: held(constraint) must say whether that constraint
  // (heat_rate, dynamic_pressure, normal_load or all) held in it. Returns
  // true once the gate is decided (and from then on).
  template <class Held>
  bool Add(Held&& held) {
    ++trials_;
    for (SequentialCriterion& c : criteria_) c.Add(held(c.constraint()));
    if (!decided_ && GateDecided()) {
      decided_ = true;
      decided_at_ = trials_;
    }
    return decided_;
  }

  bool decided() const { return decided_; }
  // Trials added when the gate was decided (0 while undecided).
  std::uint64_t decided_at() const { return decided_at_; }
  std::uint64_t trials() const { return trials_; }
  // "fails", "holds" or "undecided".
  std::string Verdict() const;
  const std::vector<SequentialCriterion>& criteria() const { return criteria_; }
  // One line describing the rule, recorded in the store (stop_rule).
  std::string Rule() const;

 private:
  bool GateDecided() const;

  std::vector<SequentialCriterion> criteria_;
  std::uint64_t trials_ = 0;
  bool decided_ = false;
  std::uint64_t decided_at_ = 0;
};

}  // namespace corridor::reports
