#include "reports/confidence.h"

#include <algorithm>
#include <string>

#include <boost/math/special_functions/beta.hpp>

#include "core/common/error.h"

namespace corridor::reports {
namespace {

// The largest trial count the search may return: beyond 2^53 counts are no
// longer exact as doubles.
constexpr std::uint64_t kMaxTrials = std::uint64_t{1} << 53;

void CheckOpenUnit(double value, const char* what, const char* function) {
  if (!(value > 0.0 && value < 1.0)) {
    throw ApiError(std::string(function) + ": " + what + " must be strictly between 0 and 1, got " +
                   std::to_string(value));
  }
}

void CheckCounts(std::uint64_t successes, std::uint64_t trials, const char* function) {
  if (trials == 0) throw ApiError(std::string(function) + ": the number of trials must be >= 1");
  if (successes > trials) {
    throw ApiError(std::string(function) + ": " + std::to_string(successes) + " successes exceed " +
                   std::to_string(trials) + " trials");
  }
}

// BetaQuantile(alpha; k, n - k + 1) for 0 < k <= n: the lower bound whose
// lower tail probability is alpha.
double LowerQuantile(std::uint64_t k, std::uint64_t n, double alpha) {
  return boost::math::ibeta_inv(static_cast<double>(k), static_cast<double>(n - k + 1), alpha);
}

// BetaQuantile(1 - alpha; k + 1, n - k) for 0 <= k < n, computed from the
// upper tail alpha directly to keep its precision.
double UpperQuantile(std::uint64_t k, std::uint64_t n, double alpha) {
  return boost::math::ibetac_inv(static_cast<double>(k + 1), static_cast<double>(n - k), alpha);
}

// Whether n trials with the given failures demonstrate target at confidence.
bool Demonstrates(std::uint64_t n, std::uint64_t failures, double target, double confidence) {
  return LowerQuantile(n - failures, n, 1.0 - confidence) >= target;
}

}  // namespace

Interval ClopperPearson(std::uint64_t successes, std::uint64_t trials, double confidence) {
  CheckCounts(successes, trials, "clopper_pearson");
  CheckOpenUnit(confidence, "confidence", "clopper_pearson");
  const double alpha = 0.5 * (1.0 - confidence);
  Interval interval;
  interval.lower = successes == 0 ? 0.0 : LowerQuantile(successes, trials, alpha);
  interval.upper = successes == trials ? 1.0 : UpperQuantile(successes, trials, alpha);
  return interval;
}

double ClopperPearsonLower(std::uint64_t successes, std::uint64_t trials, double confidence) {
  CheckCounts(successes, trials, "clopper_pearson_lower");
  CheckOpenUnit(confidence, "confidence", "clopper_pearson_lower");
  return successes == 0 ? 0.0 : LowerQuantile(successes, trials, 1.0 - confidence);
}

double ClopperPearsonUpper(std::uint64_t successes, std::uint64_t trials, double confidence) {
  CheckCounts(successes, trials, "clopper_pearson_upper");
  CheckOpenUnit(confidence, "confidence", "clopper_pearson_upper");
  return successes == trials ? 1.0 : UpperQuantile(successes, trials, 1.0 - confidence);
}

std::uint64_t DemonstrationTrials(double target, double confidence, std::uint64_t failures) {
  CheckOpenUnit(target, "target", "demonstration_trials");
  CheckOpenUnit(confidence, "confidence", "demonstration_trials");
  if (failures >= kMaxTrials) throw ApiError("demonstration_trials: too many failures");
  // The lower bound grows with n for fixed failures, so bracket the answer by
  // doubling and then bisect. n = failures + 1 is the first n with a
  // non-zero bound.
  std::uint64_t bad = failures;  // known not to demonstrate (bound 0)
  std::uint64_t good = failures + 1;
  while (!Demonstrates(good, failures, target, confidence)) {
    bad = good;
    if (good >= kMaxTrials) {
      throw ApiError("demonstration_trials: demonstrating " + std::to_string(target) +
                     " needs more than 2^53 trials");
    }
    good = std::min(kMaxTrials, 2 * good);
  }
  while (good - bad > 1) {
    const std::uint64_t mid = bad + (good - bad) / 2;
    if (Demonstrates(mid, failures, target, confidence)) {
      good = mid;
    } else {
      bad = mid;
    }
  }
  return good;
}

std::uint64_t AdditionalTrials(std::uint64_t trials, std::uint64_t failures, double target,
                               double confidence) {
  if (failures > trials) {
    throw ApiError("additional_trials: " + std::to_string(failures) + " failures exceed " +
                   std::to_string(trials) + " trials");
  }
  const std::uint64_t needed = DemonstrationTrials(target, confidence, failures);
  return needed > trials ? needed - trials : 0;
}

}  // namespace corridor::reports
