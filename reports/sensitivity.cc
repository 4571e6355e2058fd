#include "reports/sensitivity.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/common/error.h"
#include "reports/statistics.h"

namespace corridor::reports {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Mean and sample standard deviation (divisor n - 1) of v.
std::pair<double, double> MeanSd(const std::vector<double>& v) {
  double mean = 0.0;
  for (const double x : v) mean += x;
  mean /= static_cast<double>(v.size());
  double ss = 0.0;
  for (const double x : v) ss += (x - mean) * (x - mean);
  return {mean, std::sqrt(ss / static_cast<double>(v.size() - 1))};
}

// The finite points of (x, y) as pairs.
std::vector<std::pair<double, double>> FinitePoints(std::span<const double> x,
                                                    std::span<const double> y, const char* what) {
  if (x.size() != y.size()) {
    throw ApiError(std::string(what) + ": x and y have different lengths");
  }
  std::vector<std::pair<double, double>> p;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (std::isfinite(x[i]) && std::isfinite(y[i])) p.emplace_back(x[i], y[i]);
  }
  return p;
}

double Cross(const std::pair<double, double>& o, const std::pair<double, double>& a,
             const std::pair<double, double>& b) {
  return (a.first - o.first) * (b.second - o.second) - (a.second - o.second) * (b.first - o.first);
}

}  // namespace

RegressionResult StandardizedRegression(std::span<const double> y,
                                        const std::vector<std::span<const double>>& x, bool ranks) {
  for (const auto& column : x) {
    if (column.size() != y.size()) {
      throw ApiError("standardized_regression: an input column's length differs from y's");
    }
  }
  RegressionResult r;
  r.coefficients.assign(x.size(), kNaN);
  r.r_squared = kNaN;
  std::vector<std::size_t> rows;
  for (std::size_t i = 0; i < y.size(); ++i) {
    bool complete = std::isfinite(y[i]);
    for (const auto& column : x) complete = complete && std::isfinite(column[i]);
    if (complete) rows.push_back(i);
  }
  r.count = rows.size();
  auto take = [&rows](std::span<const double> v, bool rank) {
    std::vector<double> out;
    out.reserve(rows.size());
    for (const std::size_t i : rows) out.push_back(v[i]);
    return rank ? AverageRanks(out) : out;
  };
  if (rows.size() < x.size() + 2) return r;
  const std::vector<double> yv = take(y, ranks);
  const auto [y_mean, y_sd] = MeanSd(yv);
  if (!(y_sd > 0.0)) return r;
  // Standardized columns of the inputs that vary.
  std::vector<std::size_t> used;
  std::vector<std::vector<double>> z;
  for (std::size_t j = 0; j < x.size(); ++j) {
    std::vector<double> v = take(x[j], ranks);
    const auto [m, sd] = MeanSd(v);
    if (!(sd > 0.0)) continue;
    for (double& e : v) e = (e - m) / sd;
    used.push_back(j);
    z.push_back(std::move(v));
  }
  const Eigen::Index n = static_cast<Eigen::Index>(rows.size());
  const Eigen::Index p = static_cast<Eigen::Index>(used.size());
  Eigen::MatrixXd a(n, p);
  Eigen::VectorXd b(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const std::size_t ui = static_cast<std::size_t>(i);
    b(i) = (yv[ui] - y_mean) / y_sd;
    for (Eigen::Index j = 0; j < p; ++j) a(i, j) = z[static_cast<std::size_t>(j)][ui];
  }
  // Centred columns make the intercept zero, so the fit needs no constant.
  Eigen::VectorXd beta = Eigen::VectorXd::Zero(p);
  if (p > 0) beta = a.colPivHouseholderQr().solve(b);
  const Eigen::VectorXd residual = b - a * beta;
  r.r_squared = 1.0 - residual.squaredNorm() / b.squaredNorm();
  for (Eigen::Index j = 0; j < p; ++j) {
    r.coefficients[used[static_cast<std::size_t>(j)]] = beta(j);
  }
  return r;
}

FilteringResult MonteCarloFiltering(std::span<const double> input, const std::vector<bool>& held) {
  if (input.size() != held.size()) {
    throw ApiError("monte_carlo_filtering: input and held have different lengths");
  }
  std::vector<double> a;
  std::vector<double> b;
  for (std::size_t i = 0; i < input.size(); ++i) {
    if (std::isnan(input[i])) continue;
    (held[i] ? a : b).push_back(input[i]);
  }
  FilteringResult f;
  f.held = a.size();
  f.broke = b.size();
  f.ks = {kNaN, kNaN, kNaN};
  if (a.empty() || b.empty()) return f;
  f.ks = KsTwoSample(a, b);
  return f;
}

std::vector<ContainmentRadius> ContainmentRadii(std::span<const double> x,
                                                std::span<const double> y,
                                                std::span<const double> probabilities) {
  for (const double p : probabilities) {
    if (!(p > 0.0 && p < 1.0)) {
      throw ApiError("containment_radii: a probability is not strictly between 0 and 1");
    }
  }
  std::vector<double> radius;
  for (const auto& [px, py] : FinitePoints(x, y, "containment_radii")) {
    radius.push_back(std::hypot(px, py));
  }
  std::vector<ContainmentRadius> out;
  if (radius.empty()) return out;
  std::sort(radius.begin(), radius.end());
  const double n = static_cast<double>(radius.size());
  for (const double p : probabilities) {
    out.push_back({p, PercentileOfSorted(radius, 100.0 * p), n * (1.0 - p) >= 1.0});
  }
  return out;
}

NormalityTest MardiaNormality(std::span<const double> x, std::span<const double> y, double level) {
  if (!(level > 0.0 && level < 1.0)) {
    throw ApiError("mardia_normality: level is not strictly between 0 and 1");
  }
  const std::vector<std::pair<double, double>> p = FinitePoints(x, y, "mardia_normality");
  NormalityTest t;
  t.count = p.size();
  t.skewness = t.skewness_statistic = t.skewness_p_value = kNaN;
  t.kurtosis = t.kurtosis_z = t.kurtosis_p_value = kNaN;
  if (p.size() < 3) return t;
  const double n = static_cast<double>(p.size());
  double mx = 0.0;
  double my = 0.0;
  for (const auto& [a, b] : p) {
    mx += a;
    my += b;
  }
  mx /= n;
  my /= n;
  double sxx = 0.0;
  double sxy = 0.0;
  double syy = 0.0;
  for (const auto& [a, b] : p) {
    sxx += (a - mx) * (a - mx);
    sxy += (a - mx) * (b - my);
    syy += (b - my) * (b - my);
  }
  sxx /= n;
  sxy /= n;
  syy /= n;
  const double det = sxx * syy - sxy * sxy;
  if (!(det > 1e-14 * sxx * syy) || !(det > 0.0)) return t;
  // Inverse covariance.
  const double ixx = syy / det;
  const double ixy = -sxy / det;
  const double iyy = sxx / det;
  std::vector<double> u(p.size());
  std::vector<double> v(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    u[i] = p[i].first - mx;
    v[i] = p[i].second - my;
  }
  double skew = 0.0;
  double kurt = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    // w = S^-1 (p_i - m), then d_ij = w . (p_j - m).
    const double wx = ixx * u[i] + ixy * v[i];
    const double wy = ixy * u[i] + iyy * v[i];
    const double dii = wx * u[i] + wy * v[i];
    kurt += dii * dii;
    double row = 0.0;
    for (std::size_t j = 0; j < p.size(); ++j) {
      const double d = wx * u[j] + wy * v[j];
      row += d * d * d;
    }
    skew += row;
  }
  t.skewness = skew / (n * n);
  t.skewness_statistic = n * t.skewness / 6.0;
  // Chi-square survival function with 4 degrees of freedom.
  const double h = 0.5 * t.skewness_statistic;
  t.skewness_p_value = std::exp(-h) * (1.0 + h);
  t.kurtosis = kurt / n;
  t.kurtosis_z = (t.kurtosis - 8.0) / std::sqrt(64.0 / n);
  t.kurtosis_p_value = std::erfc(std::abs(t.kurtosis_z) / std::sqrt(2.0));
  t.normal = t.skewness_p_value >= level && t.kurtosis_p_value >= level;
  return t;
}

std::vector<std::pair<double, double>> ConvexHull(std::vector<std::pair<double, double>> points) {
  std::erase_if(points, [](const std::pair<double, double>& q) {
    return !std::isfinite(q.first) || !std::isfinite(q.second);
  });
  std::sort(points.begin(), points.end());
  points.erase(std::unique(points.begin(), points.end()), points.end());
  if (points.size() < 3) return points;
  std::vector<std::pair<double, double>> hull(2 * points.size());
  std::size_t k = 0;
  for (const auto& q : points) {
    while (k >= 2 && Cross(hull[k - 2], hull[k - 1], q) <= 0.0) --k;
    hull[k++] = q;
  }
  const std::size_t lower = k + 1;
  for (std::size_t i = points.size() - 1; i-- > 0;) {
    while (k >= lower && Cross(hull[k - 2], hull[k - 1], points[i]) <= 0.0) --k;
    hull[k++] = points[i];
  }
  hull.resize(k - 1);
  return hull;
}

}  // namespace corridor::reports
