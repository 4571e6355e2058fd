#include "reports/hypothesis.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include <boost/math/distributions/complement.hpp>
#include <boost/math/distributions/hypergeometric.hpp>

#include "core/common/error.h"
#include "reports/statistics.h"

namespace corridor::reports {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Relative tolerance under which two table probabilities count as equal in
// Fisher's test.
constexpr double kFisherTieTolerance = 1e-7;

// The largest n_b * n_c for which KsTwoSample computes an exact p-value:
// beyond it the path sum would take minutes.
constexpr std::uint64_t kKsExactMaxProduct = 10'000'000'000;

void CheckRateCounts(std::uint64_t events, std::uint64_t trials, const char* campaign,
                     const char* function) {
  if (trials == 0) {
    throw ApiError(std::string(function) + ": the " + campaign + " campaign has no trials");
  }
  if (events > trials) {
    throw ApiError(std::string(function) + ": the " + campaign + " campaign has " +
                   std::to_string(events) + " events in only " + std::to_string(trials) +
                   " trials");
  }
}

double RateShift(std::uint64_t be, std::uint64_t bn, std::uint64_t ce, std::uint64_t cn) {
  return static_cast<double>(ce) / static_cast<double>(cn) -
         static_cast<double>(be) / static_cast<double>(bn);
}

// 2 (1 - Phi(z)) for the standard normal Phi, without cancellation.
double TwoSidedNormalTail(double z) { return std::erfc(z / std::numbers::sqrt2); }

// The non-NaN values of a sample, sorted; throws if there are none.
std::vector<double> FiniteSorted(std::span<const double> values, const char* which,
                                 const char* function) {
  std::vector<double> kept;
  kept.reserve(values.size());
  for (double v : values) {
    if (!std::isnan(v)) kept.push_back(v);
  }
  if (kept.empty()) {
    throw ApiError(std::string(function) + ": the " + which + " sample has no non-NaN values");
  }
  std::sort(kept.begin(), kept.end());
  return kept;
}

// The survival function of the Kolmogorov distribution (the limit of
// sqrt(n) D_n), Q(z) = 2 sum_{k>=1} (-1)^(k-1) exp(-2 k^2 z^2). For small z
// that alternating series converges slowly, so there Q = 1 - P with the
// equivalent (Jacobi-transformed) form
// P(z) = sqrt(2 pi) / z sum_{k>=1} exp(-(2k - 1)^2 pi^2 / (8 z^2)).
double KolmogorovSf(double z) {
  if (!(z > 0.0)) return 1.0;
  if (z < 1.0) {
    const double c = -std::numbers::pi * std::numbers::pi / (8.0 * z * z);
    double sum = 0.0;
    for (int k = 1; k <= 64; ++k) {
      const double odd = static_cast<double>(2 * k - 1);
      const double term = std::exp(c * odd * odd);
      sum += term;
      if (term <= 1e-17 * sum) break;
    }
    return 1.0 - std::sqrt(2.0 * std::numbers::pi) / z * sum;
  }
  double sum = 0.0;
  for (int k = 1; k <= 64; ++k) {
    const double kk = static_cast<double>(k);
    const double term = std::exp(-2.0 * kk * kk * z * z);
    sum += (k % 2 == 1) ? term : -term;
    if (term <= 1e-17 * sum) break;
  }
  return std::clamp(2.0 * sum, 0.0, 1.0);
}

// P(D >= k / n) for two samples of the same size n from one continuous
// distribution, by the reflection principle:
// 2 sum_{j>=1} (-1)^(j-1) C(2n, n - j k) / C(2n, n). The terms fall like
// exp(-2 j^2 z^2) with z = D sqrt(n / 2); callers use it for z >= 1, where
// the alternating sum loses no precision. Each ratio of binomial
// coefficients is the product prod_{i=1..t} (n - t + i) / (n + i), t = j k.
double KsEqualSizesSf(std::uint64_t n, std::uint64_t k) {
  double sum = 0.0;
  for (std::uint64_t j = 1; j * k <= n; ++j) {
    const std::uint64_t t = j * k;
    double ratio = 1.0;
    for (std::uint64_t i = 1; i <= t && ratio > 0.0; ++i) {
      ratio *= static_cast<double>(n - t + i) / static_cast<double>(n + i);
    }
    if (ratio == 0.0) break;
    sum += (j % 2 == 1) ? ratio : -ratio;
  }
  return std::clamp(2.0 * sum, 0.0, 1.0);
}

// P(D >= h / (m n)) for two independent samples of sizes m and n from the
// same continuous distribution, with h >= 1 the distance in units of
// 1 / (m n). The pooled sorted sample is a uniformly random lattice path from
// (0, 0) to (m, n), where step i -> i + 1 takes the next baseline value and
// j -> j + 1 the next candidate one; D reaches h exactly when the path meets
// a point with |i n - j m| >= h. From (i, j) the next value is a baseline one
// with probability (m - i) / (m + n - i - j). prob[j] carries the probability
// of having reached (i, j) without meeting the boundary, row by row; mass
// arriving on the boundary is added to the answer and removed.
double KsExactSf(std::uint64_t m, std::uint64_t n, std::uint64_t h) {
  const auto mi = static_cast<std::int64_t>(m);
  const auto ni = static_cast<std::int64_t>(n);
  const auto hi = static_cast<std::int64_t>(h);
  const auto outside = [&](std::int64_t i, std::int64_t j) {
    const std::int64_t gap = i * ni - j * mi;
    return gap >= hi || -gap >= hi;
  };
  // The j range of row i inside the boundary: first_inside(i) .. last_inside(i).
  const auto first_inside = [&](std::int64_t i) -> std::int64_t {
    const std::int64_t low = i * ni - hi;
    return low < 0 ? 0 : low / mi + 1;
  };
  const auto last_inside = [&](std::int64_t i) -> std::int64_t {
    return std::min(ni, (i * ni + hi - 1) / mi);
  };
  const double total = static_cast<double>(m + n);
  std::vector<double> prob(n + 1, 0.0);
  double reached = 0.0;
  std::int64_t previous_first = 0;
  for (std::int64_t i = 0; i <= mi; ++i) {
    const std::int64_t first = first_inside(i);
    const std::int64_t last = last_inside(i);
    // Cells left of the band still hold row i - 1 mass that moves right onto
    // the boundary; one cell right of the band receives mass from its left.
    const std::int64_t from = i == 0 ? 0 : previous_first;
    const std::int64_t to = std::min(ni, last + 1);
    for (std::int64_t j = from; j <= to; ++j) {
      const auto ju = static_cast<std::size_t>(j);
      double arriving = 1.0;
      if (i > 0 || j > 0) {
        // Both steps into (i, j) leave from a point with m + n - i - j + 1
        // values still to come.
        const double from_below = i > 0 ? prob[ju] * static_cast<double>(mi - i + 1) : 0.0;
        const double from_left = j > 0 ? prob[ju - 1] * static_cast<double>(ni - j + 1) : 0.0;
        // The reciprocal does not depend on the previous cell, so it keeps
        // the division off the loop-carried dependency chain.
        const double inverse_left = 1.0 / (total - static_cast<double>(i + j) + 1.0);
        arriving = (from_below + from_left) * inverse_left;
      }
      if (outside(i, j)) {
        reached += arriving;
        prob[ju] = 0.0;
      } else {
        prob[ju] = arriving;
      }
    }
    previous_first = first;
  }
  return std::clamp(reached, 0.0, 1.0);
}

}  // namespace

TestResult TwoProportionZTest(std::uint64_t baseline_events, std::uint64_t baseline_trials,
                              std::uint64_t candidate_events, std::uint64_t candidate_trials) {
  const char* fn = "two_proportion_z_test";
  CheckRateCounts(baseline_events, baseline_trials, "baseline", fn);
  CheckRateCounts(candidate_events, candidate_trials, "candidate", fn);
  TestResult r;
  r.shift = RateShift(baseline_events, baseline_trials, candidate_events, candidate_trials);
  const double nb = static_cast<double>(baseline_trials);
  const double nc = static_cast<double>(candidate_trials);
  const double pooled = static_cast<double>(baseline_events + candidate_events) / (nb + nc);
  const double variance = pooled * (1.0 - pooled) * (1.0 / nb + 1.0 / nc);
  if (!(variance > 0.0)) {
    r.statistic = 0.0;
    r.p_value = 1.0;
    return r;
  }
  r.statistic = r.shift / std::sqrt(variance);
  r.p_value = std::min(1.0, TwoSidedNormalTail(std::abs(r.statistic)));
  return r;
}

TestResult FisherExactTest(std::uint64_t baseline_events, std::uint64_t baseline_trials,
                           std::uint64_t candidate_events, std::uint64_t candidate_trials) {
  const char* fn = "fisher_exact_test";
  CheckRateCounts(baseline_events, baseline_trials, "baseline", fn);
  CheckRateCounts(candidate_events, candidate_trials, "candidate", fn);
  const std::uint64_t total = baseline_trials + candidate_trials;
  // Boost forms sums such as draws + events in (signed) int.
  if (total >= (std::uint64_t{1} << 30)) {
    throw ApiError("fisher_exact_test: at most 2^30 - 1 trials in total are supported");
  }
  TestResult r;
  r.shift = RateShift(baseline_events, baseline_trials, candidate_events, candidate_trials);

  // Table rows: candidate, baseline; columns: events, non-events.
  const std::uint64_t a = candidate_events;
  const std::uint64_t b = candidate_trials - candidate_events;
  const std::uint64_t c = baseline_events;
  const std::uint64_t d = baseline_trials - baseline_events;
  if (a + c == 0 || b + d == 0) {
    r.statistic = kNaN;
    r.p_value = 1.0;
    return r;
  }
  r.statistic = (b == 0 || c == 0) ? std::numeric_limits<double>::infinity()
                                   : static_cast<double>(a) * static_cast<double>(d) /
                                         (static_cast<double>(b) * static_cast<double>(c));

  // Under the null hypothesis the candidate's event count is hypergeometric:
  // candidate_trials draws from total trials of which a + c had the event.
  const auto events = static_cast<unsigned>(a + c);
  const auto draws = static_cast<unsigned>(candidate_trials);
  const boost::math::hypergeometric_distribution<double> dist(events, draws,
                                                              static_cast<unsigned>(total));
  const unsigned lo = draws + events > total ? static_cast<unsigned>(draws + events - total) : 0U;
  const unsigned hi = std::min(events, draws);
  const auto observed = static_cast<unsigned>(a);
  const auto pdf = [&](unsigned x) { return boost::math::pdf(dist, x); };
  // The distribution is unimodal with its mode at floor((draws + 1)(events + 1) / (total + 2)).
  const auto mode =
      static_cast<unsigned>((std::uint64_t{draws} + 1) * (std::uint64_t{events} + 1) / (total + 2));
  const double p_observed = pdf(observed);
  const double p_mode = pdf(mode);
  if (std::abs(p_observed - p_mode) <= kFisherTieTolerance * std::max(p_observed, p_mode)) {
    r.p_value = 1.0;
    return r;
  }
  const double threshold = p_observed * (1.0 + kFisherTieTolerance);
  double p = 0.0;
  if (observed < mode) {
    // Lower tail up to the observation, plus the upper tail from the first
    // value past the mode whose probability does not exceed the threshold.
    p = boost::math::cdf(dist, observed);
    if (pdf(hi) <= threshold) {
      unsigned above = mode;  // pdf > threshold
      unsigned at_most = hi;  // pdf <= threshold
      while (at_most - above > 1) {
        const unsigned mid = above + (at_most - above) / 2;
        (pdf(mid) <= threshold ? at_most : above) = mid;
      }
      p += boost::math::cdf(boost::math::complement(dist, at_most - 1));
    }
  } else {
    // Upper tail from the observation, plus the lower tail up to the last
    // value before the mode whose probability does not exceed the threshold.
    p = boost::math::cdf(boost::math::complement(dist, observed - 1));
    if (pdf(lo) <= threshold) {
      unsigned at_most = lo;  // pdf <= threshold
      unsigned above = mode;  // pdf > threshold
      while (above - at_most > 1) {
        const unsigned mid = at_most + (above - at_most) / 2;
        (pdf(mid) <= threshold ? at_most : above) = mid;
      }
      p += boost::math::cdf(dist, at_most);
    }
  }
  r.p_value = std::clamp(p, 0.0, 1.0);
  return r;
}

TestResult KsTwoSample(std::span<const double> baseline, std::span<const double> candidate,
                       KsMethod method) {
  const char* fn = "ks_two_sample";
  const std::vector<double> xb = FiniteSorted(baseline, "baseline", fn);
  const std::vector<double> xc = FiniteSorted(candidate, "candidate", fn);
  const std::uint64_t nb = xb.size();
  const std::uint64_t nc = xc.size();
  // Walk both sorted samples together; after consuming every copy of a value
  // v, ib / nb and ic / nc are the two empirical CDFs at v. Their difference
  // is kept as the exact integer ib * nc - ic * nb.
  std::size_t ib = 0;
  std::size_t ic = 0;
  std::uint64_t largest = 0;
  while (ib < xb.size() && ic < xc.size()) {
    const double v = std::min(xb[ib], xc[ic]);
    while (ib < xb.size() && xb[ib] == v) ++ib;
    while (ic < xc.size() && xc[ic] == v) ++ic;
    const std::uint64_t fb = ib * nc;
    const std::uint64_t fc = ic * nb;
    largest = std::max(largest, fb > fc ? fb - fc : fc - fb);
  }
  TestResult r;
  r.statistic = static_cast<double>(largest) / (static_cast<double>(nb) * static_cast<double>(nc));
  const bool exact = method == KsMethod::exact ||
                     (method == KsMethod::automatic && std::max(nb, nc) <= kKsExactMaxSize);
  if (method == KsMethod::exact && nb * nc > kKsExactMaxProduct) {
    throw ApiError("ks_two_sample: the exact p-value is limited to n_b * n_c <= 1e10, got " +
                   std::to_string(nb) + " * " + std::to_string(nc) + "; use KsMethod::asymptotic");
  }
  if (largest == 0) {
    r.p_value = 1.0;
  } else if (exact && nb == nc && largest / nb * (largest / nb) >= 2 * nb) {
    // Equal sizes and z = D sqrt(n / 2) >= 1: the closed form is exact there
    // and much cheaper than the path sum, whose cost grows with D.
    r.p_value = KsEqualSizesSf(nb, largest / nb);
  } else if (exact) {
    r.p_value = KsExactSf(nb, nc, largest);
  } else {
    const double en =
        static_cast<double>(nb) * static_cast<double>(nc) / static_cast<double>(nb + nc);
    r.p_value = KolmogorovSf(std::sqrt(en) * r.statistic);
  }
  r.shift = PercentileOfSorted(xc, 50.0) - PercentileOfSorted(xb, 50.0);
  return r;
}

TestResult MannWhitneyU(std::span<const double> baseline, std::span<const double> candidate) {
  const char* fn = "mann_whitney_u";
  const std::vector<double> xb = FiniteSorted(baseline, "baseline", fn);
  const std::vector<double> xc = FiniteSorted(candidate, "candidate", fn);
  std::vector<double> pooled(xb);
  pooled.insert(pooled.end(), xc.begin(), xc.end());
  const std::vector<double> ranks = AverageRanks(pooled);
  double rank_sum = 0.0;
  for (std::size_t i = 0; i < xb.size(); ++i) rank_sum += ranks[i];
  const double nb = static_cast<double>(xb.size());
  const double nc = static_cast<double>(xc.size());
  const double n = nb + nc;

  // Tie groups of the pooled sample.
  std::sort(pooled.begin(), pooled.end());
  double tie_term = 0.0;
  for (std::size_t start = 0; start < pooled.size();) {
    std::size_t end = start + 1;
    while (end < pooled.size() && pooled[end] == pooled[start]) ++end;
    const double t = static_cast<double>(end - start);
    tie_term += t * t * t - t;
    start = end;
  }

  TestResult r;
  r.statistic = rank_sum - nb * (nb + 1.0) / 2.0;
  r.shift = PercentileOfSorted(xc, 50.0) - PercentileOfSorted(xb, 50.0);
  const double u = std::max(r.statistic, nb * nc - r.statistic);
  const double sigma2 = nb * nc / 12.0 * ((n + 1.0) - tie_term / (n * (n - 1.0)));
  if (!(sigma2 > 0.0)) {
    r.p_value = 1.0;
    return r;
  }
  const double z = (u - nb * nc / 2.0 - 0.5) / std::sqrt(sigma2);
  r.p_value = std::min(1.0, TwoSidedNormalTail(z));
  return r;
}

}  // namespace corridor::reports
