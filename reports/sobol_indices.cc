#include "reports/sobol_indices.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <random>

#include "core/common/error.h"
#include "reports/statistics.h"

namespace corridor::reports {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The point estimates over the rows listed in `rows` (with repeats).
struct Estimates {
  double variance = 0.0;
  std::vector<double> first_order;
  std::vector<double> total;
};

Estimates Estimate(const SaltelliOutputs& y, const std::vector<std::size_t>& rows) {
  const std::size_t d = y.ab.size();
  const auto n = static_cast<double>(rows.size());
  double mean = 0.0;
  for (const std::size_t j : rows) mean += y.a[j] + y.b[j];
  mean /= 2.0 * n;
  double variance = 0.0;
  for (const std::size_t j : rows) {
    variance += (y.a[j] - mean) * (y.a[j] - mean) + (y.b[j] - mean) * (y.b[j] - mean);
  }
  variance /= 2.0 * n;
  Estimates e;
  e.variance = variance;
  e.first_order.assign(d, kNaN);
  e.total.assign(d, kNaN);
  if (!(variance > 0.0) || rows.size() < 2) return e;
  for (std::size_t i = 0; i < d; ++i) {
    double first = 0.0;
    double total = 0.0;
    for (const std::size_t j : rows) {
      first += (y.b[j] - mean) * (y.ab[i][j] - y.a[j]);
      total += (y.a[j] - y.ab[i][j]) * (y.a[j] - y.ab[i][j]);
    }
    e.first_order[i] = first / n / variance;
    e.total[i] = total / (2.0 * n) / variance;
  }
  return e;
}

}  // namespace

SobolIndices EstimateSobolIndices(const SaltelliOutputs& outputs, const SobolOptions& options) {
  const std::size_t n = outputs.a.size();
  if (outputs.b.size() != n) {
    throw ApiError(fmt::format("sobol_indices: f(A) has {} rows and f(B) {}", n, outputs.b.size()));
  }
  if (outputs.ab.empty()) throw ApiError("sobol_indices: no A_B matrix (no input)");
  for (std::size_t i = 0; i < outputs.ab.size(); ++i) {
    if (outputs.ab[i].size() != n) {
      throw ApiError(fmt::format("sobol_indices: f(A_B^({})) has {} rows, f(A) has {}", i,
                                 outputs.ab[i].size(), n));
    }
  }
  const auto finite = [](const std::vector<double>& v) {
    for (const double x : v) {
      if (!std::isfinite(x)) return false;
    }
    return true;
  };
  bool all_finite = finite(outputs.a) && finite(outputs.b);
  for (const auto& v : outputs.ab) all_finite = all_finite && finite(v);
  if (!all_finite) throw ApiError("sobol_indices: the outputs must be finite");
  if (options.bootstrap_resamples < 1) {
    throw ApiError("sobol_indices: bootstrap_resamples must be at least 1");
  }
  if (!(options.confidence > 0.0 && options.confidence < 1.0)) {
    throw ApiError(
        fmt::format("sobol_indices: confidence must be in (0, 1), got {}", options.confidence));
  }

  const std::size_t d = outputs.ab.size();
  std::vector<std::size_t> all(n);
  for (std::size_t j = 0; j < n; ++j) all[j] = j;
  const Estimates point = Estimate(outputs, all);

  SobolIndices r;
  r.rows = n;
  r.variance = point.variance;
  r.first_order.assign(d, {kNaN, kNaN, kNaN});
  r.total.assign(d, {kNaN, kNaN, kNaN});
  if (n < 2 || !(point.variance > 0.0)) return r;

  // Bootstrap over rows: every resample keeps the rows' groups together.
  std::mt19937_64 engine(options.bootstrap_seed);
  std::uniform_int_distribution<std::size_t> pick(0, n - 1);
  std::vector<std::vector<double>> first(d);
  std::vector<std::vector<double>> total(d);
  std::vector<std::size_t> rows(n);
  for (std::size_t k = 0; k < options.bootstrap_resamples; ++k) {
    for (std::size_t j = 0; j < n; ++j) rows[j] = pick(engine);
    const Estimates e = Estimate(outputs, rows);
    for (std::size_t i = 0; i < d; ++i) {
      if (std::isfinite(e.first_order[i])) first[i].push_back(e.first_order[i]);
      if (std::isfinite(e.total[i])) total[i].push_back(e.total[i]);
    }
  }
  const double lower_percent = 50.0 * (1.0 - options.confidence);
  const double upper_percent = 100.0 - lower_percent;
  const double percents[] = {lower_percent, upper_percent};
  const auto interval = [&](double estimate, const std::vector<double>& resampled) {
    SobolIndex s{estimate, kNaN, kNaN};
    if (!resampled.empty()) {
      const std::vector<double> bounds = Percentiles(resampled, percents);
      s.lower = bounds[0];
      s.upper = bounds[1];
    }
    return s;
  };
  for (std::size_t i = 0; i < d; ++i) {
    r.first_order[i] = interval(point.first_order[i], first[i]);
    r.total[i] = interval(point.total[i], total[i]);
  }
  return r;
}

}  // namespace corridor::reports
