#include "reports/statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include <boost/math/distributions/students_t.hpp>

#include "core/common/error.h"

namespace corridor::reports {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The non-NaN values of values, sorted in non-decreasing order.
std::vector<double> SortedWithoutNan(std::span<const double> values) {
  std::vector<double> kept;
  kept.reserve(values.size());
  for (double v : values) {
    if (!std::isnan(v)) kept.push_back(v);
  }
  std::sort(kept.begin(), kept.end());
  return kept;
}

void CheckPercent(double percent) {
  if (!(percent >= 0.0 && percent <= 100.0)) {
    throw ApiError("percentile: percent must be within [0, 100], got " + std::to_string(percent));
  }
}

// The arithmetic mean of a non-empty sample, refined by a second pass: the
// mean of the residuals about the first estimate corrects its rounding error.
double StableMean(std::span<const double> values) {
  const double n = static_cast<double>(values.size());
  double first = 0.0;
  for (double v : values) first += v;
  first /= n;
  if (!std::isfinite(first)) return first;  // infinities (or overflow) decide it
  double correction = 0.0;
  for (double v : values) correction += v - first;
  return first + correction / n;
}

// Pearson correlation of two equally long samples with at least two values;
// NaN when either sample is constant. The result is clamped to [-1, 1].
double Pearson(std::span<const double> x, std::span<const double> y) {
  const double mx = StableMean(x);
  const double my = StableMean(y);
  double sxx = 0.0;
  double syy = 0.0;
  double sxy = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double dx = x[i] - mx;
    const double dy = y[i] - my;
    sxx += dx * dx;
    syy += dy * dy;
    sxy += dx * dy;
  }
  if (sxx == 0.0 || syy == 0.0) return kNaN;
  return std::clamp(sxy / std::sqrt(sxx * syy), -1.0, 1.0);
}

bool AllEqual(std::span<const double> values) {
  return std::all_of(values.begin(), values.end(), [&](double v) { return v == values.front(); });
}

// Counts values into the bins of hist.edges (already set and valid).
void FillBins(std::span<const double> values, Histogram& hist) {
  hist.counts.assign(hist.edges.size() - 1, 0);
  const double first = hist.edges.front();
  const double last = hist.edges.back();
  for (double v : values) {
    if (std::isnan(v)) {
      ++hist.nan_count;
    } else if (v < first || v > last) {
      ++hist.outside;
    } else if (v == last) {
      ++hist.counts.back();
    } else {
      // The first edge greater than v closes v's bin on the right.
      const auto upper = std::upper_bound(hist.edges.begin(), hist.edges.end(), v);
      ++hist.counts[static_cast<std::size_t>(upper - hist.edges.begin()) - 1];
    }
  }
}

}  // namespace

double PercentileOfSorted(std::span<const double> sorted, double percent) {
  CheckPercent(percent);
  if (sorted.empty()) throw ApiError("percentile: the sample has no values");
  const std::size_t n = sorted.size();
  const double h = static_cast<double>(n - 1) * (percent / 100.0);
  const double below = std::floor(h);
  const auto lo = std::min(static_cast<std::size_t>(below), n - 1);
  const std::size_t hi = std::min(lo + 1, n - 1);
  const double t = h - below;
  const double a = sorted[lo];
  const double b = sorted[hi];
  if (t == 0.0 || a == b) return a;
  // Interpolate from the nearer end, as numpy does, so that the result is
  // exact at both ends and monotone in t.
  const double diff = b - a;
  return t < 0.5 ? a + diff * t : b - diff * (1.0 - t);
}

std::vector<double> Percentiles(std::span<const double> values, std::span<const double> percents) {
  for (double p : percents) CheckPercent(p);
  const std::vector<double> sorted = SortedWithoutNan(values);
  if (sorted.empty()) throw ApiError("percentiles: the sample has no non-NaN values");
  std::vector<double> result;
  result.reserve(percents.size());
  for (double p : percents) result.push_back(PercentileOfSorted(sorted, p));
  return result;
}

double Median(std::span<const double> values) {
  const std::vector<double> sorted = SortedWithoutNan(values);
  if (sorted.empty()) throw ApiError("median: the sample has no non-NaN values");
  return PercentileOfSorted(sorted, 50.0);
}

SampleSummary Summarize(std::span<const double> values, std::span<const double> percents) {
  for (double p : percents) CheckPercent(p);
  const std::vector<double> sorted = SortedWithoutNan(values);
  SampleSummary s;
  s.count = sorted.size();
  s.nan_count = values.size() - sorted.size();
  s.percentiles.reserve(percents.size());
  if (sorted.empty()) {
    s.mean = s.std = s.min = s.max = kNaN;
    for (double p : percents) s.percentiles.push_back({p, kNaN});
    return s;
  }
  s.min = sorted.front();
  s.max = sorted.back();
  s.mean = StableMean(sorted);
  if (s.count < 2 || !std::isfinite(s.mean)) {
    s.std = kNaN;
  } else {
    // Corrected two-pass variance: the squared sum of residuals, less the
    // (tiny) square of their sum that rounding of the mean leaves behind.
    double squares = 0.0;
    double residual = 0.0;
    for (double v : sorted) {
      const double d = v - s.mean;
      squares += d * d;
      residual += d;
    }
    const double n = static_cast<double>(s.count);
    const double variance = (squares - residual * residual / n) / (n - 1.0);
    s.std = std::sqrt(std::max(variance, 0.0));
  }
  for (double p : percents) s.percentiles.push_back({p, PercentileOfSorted(sorted, p)});
  return s;
}

std::vector<double> AverageRanks(std::span<const double> values) {
  const std::size_t n = values.size();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  for (double v : values) {
    if (std::isnan(v)) throw ApiError("average_ranks: NaN has no rank");
  }
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return values[a] < values[b]; });
  std::vector<double> ranks(n);
  std::size_t start = 0;
  while (start < n) {
    std::size_t end = start + 1;
    while (end < n && values[order[end]] == values[order[start]]) ++end;
    // Positions start..end-1 (0-based) hold ranks start+1..end; their mean.
    const double rank = 0.5 * static_cast<double>(start + 1 + end);
    for (std::size_t i = start; i < end; ++i) ranks[order[i]] = rank;
    start = end;
  }
  return ranks;
}

RankCorrelation Spearman(std::span<const double> x, std::span<const double> y) {
  if (x.size() != y.size()) {
    throw ApiError("spearman: x has " + std::to_string(x.size()) + " values but y has " +
                   std::to_string(y.size()));
  }
  std::vector<double> kx;
  std::vector<double> ky;
  kx.reserve(x.size());
  ky.reserve(y.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (std::isnan(x[i]) || std::isnan(y[i])) continue;
    kx.push_back(x[i]);
    ky.push_back(y[i]);
  }
  RankCorrelation r;
  r.count = kx.size();
  if (r.count < 2 || AllEqual(kx) || AllEqual(ky)) {
    r.rho = r.p_value = kNaN;
    return r;
  }
  r.rho = Pearson(AverageRanks(kx), AverageRanks(ky));
  if (r.count == 2) {
    r.p_value = kNaN;
  } else if (std::abs(r.rho) == 1.0) {
    r.p_value = 0.0;
  } else {
    const double dof = static_cast<double>(r.count - 2);
    const double t = r.rho * std::sqrt(dof / ((1.0 + r.rho) * (1.0 - r.rho)));
    const boost::math::students_t_distribution<double> dist(dof);
    r.p_value = std::min(1.0, 2.0 * boost::math::cdf(dist, -std::abs(t)));
  }
  return r;
}

double EmpiricalCdf::operator()(double x) const {
  if (values.empty()) throw ApiError("EmpiricalCdf: the sample is empty");
  if (std::isnan(x)) throw ApiError("EmpiricalCdf: cannot evaluate at NaN");
  const auto upper = std::upper_bound(values.begin(), values.end(), x);
  if (upper == values.begin()) return 0.0;
  return probabilities[static_cast<std::size_t>(upper - values.begin()) - 1];
}

EmpiricalCdf MakeEmpiricalCdf(std::span<const double> values) {
  const std::vector<double> sorted = SortedWithoutNan(values);
  EmpiricalCdf cdf;
  cdf.count = sorted.size();
  cdf.nan_count = values.size() - sorted.size();
  const double n = static_cast<double>(sorted.size());
  for (std::size_t i = 0; i < sorted.size(); ++i) {
    // Record each distinct value once, at the last of its copies.
    if (i + 1 < sorted.size() && sorted[i + 1] == sorted[i]) continue;
    cdf.values.push_back(sorted[i]);
    cdf.probabilities.push_back(static_cast<double>(i + 1) / n);
  }
  return cdf;
}

Histogram MakeHistogram(std::span<const double> values, std::size_t bins) {
  if (bins == 0) throw ApiError("histogram: the number of bins must be at least 1");
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  bool any = false;
  for (double v : values) {
    if (std::isnan(v)) continue;
    if (std::isinf(v)) throw ApiError("histogram: cannot bin an infinite value into equal bins");
    lo = std::min(lo, v);
    hi = std::max(hi, v);
    any = true;
  }
  if (!any) {
    lo = 0.0;
    hi = 1.0;
  } else if (lo == hi) {
    lo -= 0.5;
    hi += 0.5;
  }
  Histogram hist;
  hist.edges.resize(bins + 1);
  const double step = (hi - lo) / static_cast<double>(bins);
  for (std::size_t i = 0; i < bins; ++i) hist.edges[i] = static_cast<double>(i) * step + lo;
  hist.edges[bins] = hi;
  FillBins(values, hist);
  return hist;
}

Histogram MakeHistogram(std::span<const double> values, std::span<const double> edges) {
  if (edges.size() < 2) throw ApiError("histogram: at least two bin edges are needed");
  for (std::size_t i = 0; i < edges.size(); ++i) {
    if (!std::isfinite(edges[i])) throw ApiError("histogram: bin edges must be finite");
    if (i > 0 && !(edges[i] > edges[i - 1])) {
      throw ApiError("histogram: bin edges must be strictly increasing");
    }
  }
  Histogram hist;
  hist.edges.assign(edges.begin(), edges.end());
  FillBins(values, hist);
  return hist;
}

}  // namespace corridor::reports
