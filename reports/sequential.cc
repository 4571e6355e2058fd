#include "reports/sequential.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/common/error.h"

namespace corridor::reports {
namespace {

double LogBeta(double a, double b) { return std::lgamma(a) + std::lgamma(b) - std::lgamma(a + b); }

void CheckProbability(double p, const char* what) {
  if (!(p > 0.0 && p < 1.0)) {
    throw ApiError(fmt::format("{} must be strictly between 0 and 1, got {}", what, p));
  }
}

}  // namespace

double LogMixtureMartingale(std::uint64_t held, std::uint64_t trials, double p, double a,
                            double b) {
  CheckProbability(p, "p");
  if (held > trials) throw ApiError("log_mixture_martingale: held exceeds trials");
  if (!(a > 0.0 && b > 0.0)) throw ApiError("log_mixture_martingale: a and b must be positive");
  const double k = static_cast<double>(held);
  const double f = static_cast<double>(trials - held);
  return LogBeta(a + k, b + f) - LogBeta(a, b) - k * std::log(p) - f * std::log1p(-p);
}

Interval MixtureConfidenceInterval(std::uint64_t held, std::uint64_t trials, double alpha, double a,
                                   double b) {
  CheckProbability(alpha, "alpha");
  const double threshold = -std::log(alpha);
  const double phat =
      trials == 0 ? a / (a + b) : static_cast<double>(held) / static_cast<double>(trials);
  auto inside = [&](double p) { return LogMixtureMartingale(held, trials, p, a, b) < threshold; };
  // Bisection between a point known inside (near phat) and one outside (or
  // the end of [0, 1]).
  auto edge = [&](double in, double out) {
    if (inside(out)) return out;
    for (int i = 0; i < 200 && std::abs(out - in) > 1e-12; ++i) {
      const double mid = 0.5 * (in + out);
      (inside(mid) ? in : out) = mid;
    }
    return in;
  };
  const double centre = std::clamp(phat, 1e-15, 1.0 - 1e-15);
  Interval r;
  // M_n(p) has its minimum (<= 1) at phat and grows away from it.
  r.lower = edge(centre, 1e-300);
  r.upper = edge(centre, 1.0 - 1e-16);
  if (r.lower <= 1e-300) r.lower = 0.0;
  if (r.upper >= 1.0 - 1e-16) r.upper = 1.0;
  return r;
}

const char* ToString(SequentialDecision decision) {
  switch (decision) {
    case SequentialDecision::holds:
      return "holds";
    case SequentialDecision::fails:
      return "fails";
    case SequentialDecision::undecided:
      break;
  }
  return "undecided";
}

SequentialCriterion::SequentialCriterion(std::string name, std::string constraint, double target,
                                         double alpha, double prior_weight)
    : name_(std::move(name)), constraint_(std::move(constraint)), target_(target), alpha_(alpha) {
  CheckProbability(target, "target");
  CheckProbability(alpha, "alpha");
  if (!(prior_weight > 0.0 && std::isfinite(prior_weight))) {
    throw ApiError("SequentialCriterion: prior_weight must be positive");
  }
  a_ = prior_weight * target;
  b_ = prior_weight * (1.0 - target);
  threshold_ = -std::log(alpha);
}

SequentialDecision SequentialCriterion::Add(bool held) {
  // ln M_{n+1} - ln M_n: the mixture's predictive probability of the outcome
  // over p's.
  const double n = static_cast<double>(trials_);
  const double k = static_cast<double>(held_);
  if (held) {
    log_m_ += std::log((a_ + k) / (a_ + b_ + n)) - std::log(target_);
    ++held_;
  } else {
    log_m_ += std::log((b_ + n - k) / (a_ + b_ + n)) - std::log1p(-target_);
  }
  ++trials_;
  if (decision_ == SequentialDecision::undecided && log_m_ >= threshold_) {
    const double phat = static_cast<double>(held_) / static_cast<double>(trials_);
    if (phat != target_) {
      decision_ = phat > target_ ? SequentialDecision::holds : SequentialDecision::fails;
      decided_at_ = trials_;
    }
  }
  return decision_;
}

SequentialStop::SequentialStop(const Criteria& criteria, double prior_weight) {
  for (const Criterion& c : criteria.items) {
    if (c.kind != Criterion::Kind::kProbability) continue;
    criteria_.emplace_back(c.name, c.constraint, c.probability_at_least, 1.0 - c.confidence,
                           prior_weight);
  }
  if (criteria_.empty()) {
    throw InputError(criteria.source, 0, "criteria",
                     "at least one probability criterion (constraint + probability_at_least) to "
                     "decide sequentially");
  }
}

bool SequentialStop::GateDecided() const {
  bool all_hold = true;
  for (const SequentialCriterion& c : criteria_) {
    if (c.decision() == SequentialDecision::fails) return true;
    all_hold = all_hold && c.decision() == SequentialDecision::holds;
  }
  return all_hold;
}

std::string SequentialStop::Verdict() const {
  if (!decided_) return "undecided";
  for (const SequentialCriterion& c : criteria_) {
    if (c.decision() == SequentialDecision::fails) return "fails";
  }
  return "holds";
}

std::string SequentialStop::Rule() const {
  std::string s =
      "beta-binomial mixture confidence sequence (Ville): stop when a criterion is decided to "
      "fail or all are decided to hold;";
  for (const SequentialCriterion& c : criteria_) {
    s += fmt::format(" [{}: P({}) >= {:.6g} at alpha {:.6g}, prior Beta({:.6g}, {:.6g})]", c.name(),
                     c.constraint(), c.target(), c.alpha(), c.prior_a(), c.prior_b());
  }
  return s;
}

}  // namespace corridor::reports
