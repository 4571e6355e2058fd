#include "reports/sequential.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "core/common/error.h"
#include "reports/confidence.h"
#include "reports/criteria.h"
#include "tests/reports/reference_data.h"

namespace corridor::reports {
namespace {

using testing::ReferenceData;

TEST(MixtureMartingale, MatchesScipyBetaln) {
  const ReferenceData ref("sequential.csv");
  for (const std::string& name : ref.cases()) {
    SCOPED_TRACE(name);
    const std::vector<double>& r = ref.values(name, "row");
    const auto k = static_cast<std::uint64_t>(r[0]);
    const auto n = static_cast<std::uint64_t>(r[1]);
    EXPECT_NEAR(LogMixtureMartingale(k, n, r[2], r[3], r[4]), r[6], 1e-9 * std::abs(r[6]) + 1e-10);
    const Interval cs = MixtureConfidenceInterval(k, n, r[5], r[3], r[4]);
    EXPECT_NEAR(cs.lower, r[7], 1e-9);
    EXPECT_NEAR(cs.upper, r[8], 1e-9);
  }
}

TEST(MixtureMartingale, IncrementalEvidenceEqualsClosedForm) {
  SequentialCriterion c("c", "heat_rate", 0.97, 0.05);
  std::mt19937_64 rng(7);
  std::bernoulli_distribution trial(0.96);
  for (int i = 0; i < 500; ++i) c.Add(trial(rng));
  EXPECT_NEAR(c.log_evidence(),
              LogMixtureMartingale(c.held(), c.trials(), 0.97, c.prior_a(), c.prior_b()), 1e-9);
}

// The fractions of `sequences` Bernoulli(p) sequences of up to `horizon`
// trials in which the criterion "P >= target" is ever decided to hold and to
// fail.
struct Rates {
  double holds = 0.0;
  double fails = 0.0;
};
Rates RealizedRates(double p, double target, double alpha, int sequences, int horizon,
                    std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::bernoulli_distribution trial(p);
  int holds = 0;
  int fails = 0;
  for (int s = 0; s < sequences; ++s) {
    SequentialCriterion c("c", "all", target, alpha);
    for (int i = 0; i < horizon && c.decision() == SequentialDecision::undecided; ++i) {
      c.Add(trial(rng));
    }
    holds += c.decision() == SequentialDecision::holds ? 1 : 0;
    fails += c.decision() == SequentialDecision::fails ? 1 : 0;
  }
  return {static_cast<double>(holds) / sequences, static_cast<double>(fails) / sequences};
}

// The realized error rate under repeated looks stays below the nominal
// alpha: 10^4 sequences, a look after every trial. At p = target a wrong
// "fails" and a wrong "holds" are bounded together; just below the target
// "holds" is the wrong answer, just above it "fails". The slack is three
// binomial standard deviations of the estimate.
TEST(SequentialCriterion, RealizedErrorStaysUnderNominalWithRepeatedLooks) {
  constexpr int kSequences = 10000;
  constexpr double kAlpha = 0.05;
  const double slack = 3.0 * std::sqrt(kAlpha * (1 - kAlpha) / kSequences);
  const Rates at_target = RealizedRates(0.9, 0.9, kAlpha, kSequences, 2000, 1);
  const Rates below = RealizedRates(0.895, 0.9, kAlpha, kSequences, 2000, 2);
  const Rates high = RealizedRates(0.9973, 0.9973, kAlpha, kSequences, 3000, 3);
  EXPECT_LE(at_target.holds + at_target.fails, kAlpha + slack);
  EXPECT_LE(below.holds, kAlpha + slack);
  EXPECT_LE(high.fails, kAlpha + slack);
  // The measured rates, for docs/reports.md.
  RecordProperty("p_0.9_target_0.9_decided", std::to_string(at_target.holds + at_target.fails));
  RecordProperty("p_0.895_target_0.9_holds", std::to_string(below.holds));
  RecordProperty("p_0.9973_target_0.9973_fails", std::to_string(high.fails));
}

// The same looks with a fixed-size Clopper-Pearson test recomputed every 20
// trials break the nominal rate: this is why the rule above is needed (and
// shows that the simulation can detect an invalid rule).
TEST(SequentialCriterion, NaiveRepeatedClopperPearsonExceedsNominal) {
  std::mt19937_64 rng(4);
  std::bernoulli_distribution trial(0.9);
  constexpr int kSequences = 2000;
  int decided = 0;
  for (int s = 0; s < kSequences; ++s) {
    std::uint64_t held = 0;
    for (std::uint64_t n = 1; n <= 2000; ++n) {
      held += trial(rng) ? 1u : 0u;
      if (n % 20 != 0) continue;
      if (ClopperPearsonLower(held, n, 0.95) > 0.9 || ClopperPearsonUpper(held, n, 0.95) < 0.9) {
        ++decided;
        break;
      }
    }
  }
  EXPECT_GT(static_cast<double>(decided) / kSequences, 0.1);
  RecordProperty("naive_decided", std::to_string(static_cast<double>(decided) / kSequences));
}

TEST(SequentialCriterion, ClearViolationStopsWithinAFewTrials) {
  std::mt19937_64 rng(5);
  std::bernoulli_distribution trial(0.5);
  for (int s = 0; s < 1000; ++s) {
    SequentialCriterion c("c", "heat_rate", 0.9973, 0.05);
    while (c.decision() == SequentialDecision::undecided) c.Add(trial(rng));
    EXPECT_EQ(c.decision(), SequentialDecision::fails);
    EXPECT_LE(c.decided_at(), 20u);
  }
}

TEST(SequentialCriterion, CleanCampaignDemonstratesWhereTheClosedFormSays) {
  // Every trial holds: the first n with ln B(a + n, b) - ln B(a, b) - n ln t
  // >= ln(1 / alpha), computed here with lgamma.
  const double t = 0.9973;
  const double a = 2 * t;
  const double b = 2 * (1 - t);
  auto lbeta = [](double x, double y) {
    return std::lgamma(x) + std::lgamma(y) - std::lgamma(x + y);
  };
  std::uint64_t expected = 0;
  for (std::uint64_t n = 1; n < 100000; ++n) {
    const double nd = static_cast<double>(n);
    if (lbeta(a + nd, b) - lbeta(a, b) - nd * std::log(t) >= std::log(20.0)) {
      expected = n;
      break;
    }
  }
  SequentialCriterion c("c", "heat_rate", t, 0.05);
  while (c.decision() == SequentialDecision::undecided) c.Add(true);
  EXPECT_EQ(c.decision(), SequentialDecision::holds);
  EXPECT_EQ(c.decided_at(), expected);
  EXPECT_EQ(expected, 1122u);  // the figure sequential.h quotes
  // Clopper-Pearson at a fixed, planned size needs fewer.
  EXPECT_EQ(DemonstrationTrials(t, 0.95, 0), 1109u);
}

TEST(SequentialStop, GateIsDecidedByAFailureOrByEveryCriterionHolding) {
  const Criteria criteria = ParseCriteria(
      "criteria:\n"
      "  - constraint: heat_rate\n"
      "    probability_at_least: 0.9\n"
      "  - constraint: normal_load\n"
      "    probability_at_least: 0.9\n"
      "  - metric: miss_distance_m\n"
      "    statistic: max\n"
      "    at_most: 1000\n",
      "gate.yaml");
  {
    SequentialStop stop(criteria);
    EXPECT_EQ(stop.criteria().size(), 2u);
    // Heat rate always breaks: the gate fails as soon as that is decided.
    while (!stop.Add([](const std::string& c) { return c != "heat_rate"; })) {
    }
    EXPECT_EQ(stop.Verdict(), "fails");
    EXPECT_EQ(stop.criteria()[0].decision(), SequentialDecision::fails);
    EXPECT_LE(stop.decided_at(), 5u);
  }
  {
    SequentialStop stop(criteria);
    while (!stop.Add([](const std::string&) { return true; })) {
    }
    EXPECT_EQ(stop.Verdict(), "holds");
    EXPECT_EQ(stop.decided_at(), stop.criteria()[0].decided_at());
    EXPECT_NE(stop.Rule().find("Beta("), std::string::npos);
  }
  EXPECT_THROW(SequentialStop(ParseCriteria("criteria:\n  - metric: miss_distance_m\n"
                                            "    statistic: max\n    at_most: 1\n",
                                            "stats.yaml")),
               InputError);
  EXPECT_THROW(SequentialCriterion("c", "all", 1.0, 0.05), ApiError);
}

}  // namespace
}  // namespace corridor::reports
