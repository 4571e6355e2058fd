#pragma once
// Sensitivity and footprint statistics of `corridor report`: which sampled
// inputs drive a margin or the miss distance, and how the terminal points
// scatter about the target.
//
//  - StandardizedRegression: ordinary least squares of y on the inputs with
//    an intercept, reported as standardized regression coefficients
//    SRC_j = b_j sd(x_j) / sd(y) with the coefficient of determination R^2;
//    with ranks = true every column is first replaced by its average ranks
//    (SRRC, the rank regression of Saltelli et al.).
//  - MonteCarloFiltering: the two-sample Kolmogorov-Smirnov distance and
//    p-value between an input's values in the trials where a limit held and
//    in those where it broke (KsTwoSample, KsMethod::automatic).
//  - ContainmentRadii: radii about the target that hold a given fraction of
//    the terminal points (numpy's linear percentile of the radial distance);
//    the 50 % radius is the circular error probable (CEP).
//  - MardiaNormality: Mardia's multivariate skewness and kurtosis tests of
//    bivariate normality, used to decide whether a normal covariance
//    ellipse may describe the footprint.
//  - ConvexHull: the hull that draws an empirical footprint contour.
//
// Each function documents the numpy/scipy computation it reproduces;
// scripts/reports/make_reference.py writes the reference data the tests use.

#include <cstddef>
#include <span>
#include <utility>
#include <vector>

#include "reports/hypothesis.h"

namespace corridor::reports {

struct RegressionResult {
  // One per input column, in the given order. NaN for a column that is
  // constant over the rows used (it is left out of the fit), and all NaN when
  // the fit is not possible (fewer rows than inputs + 2, or y constant).
  std::vector<double> coefficients;
  // 1 - SS_res / SS_tot of the fit (NaN when not possible).
  double r_squared = 0.0;
  // Rows used: those where y and every input are finite.
  std::size_t count = 0;
};

// Standardized (rank-)regression of y on the columns of x. Equal to fitting
// numpy.linalg.lstsq([1, x_1, ..., x_p], y) on the complete rows and scaling
// each slope by std(x_j) / std(y); with ranks the columns are first replaced
// by scipy.stats.rankdata over the complete rows. Throws ApiError when a
// column's length differs from y's.
RegressionResult StandardizedRegression(std::span<const double> y,
                                        const std::vector<std::span<const double>>& x, bool ranks);

struct FilteringResult {
  // Values (non-NaN) of the input in trials that held and that broke.
  std::size_t held = 0;
  std::size_t broke = 0;
  // scipy.stats.ks_2samp(held_values, broke_values): statistic D, p-value,
  // and shift = Median(broke) - Median(held). NaN when a group is empty.
  TestResult ks;
};

// Monte Carlo filtering of one input by the per-trial outcome `held` (same
// length as input; throws ApiError otherwise). NaN inputs are left out.
FilteringResult MonteCarloFiltering(std::span<const double> input, const std::vector<bool>& held);

struct ContainmentRadius {
  double probability = 0.0;  // e.g. 0.5 (CEP), 0.9, 0.99
  double radius = 0.0;       // numpy.percentile(hypot(x, y), 100 p)
  // True when the sample has at least one point beyond the radius and one
  // within it at this probability: the radius lies between two order
  // statistics, n (1 - p) >= 1 (otherwise it is the largest distance seen,
  // an extrapolation the sample does not support).
  bool supported = false;
};

// Radii about the origin (the target) holding each probability of the
// points (x_i, y_i); non-finite points are left out. Empty when no point is
// finite. Throws ApiError when the lengths differ or a probability is not in
// (0, 1).
std::vector<ContainmentRadius> ContainmentRadii(std::span<const double> x,
                                                std::span<const double> y,
                                                std::span<const double> probabilities);

struct NormalityTest {
  std::size_t count = 0;
  // Mardia's b_{1,2} and the statistic n b_{1,2} / 6, chi-square with 4
  // degrees of freedom under normality.
  double skewness = 0.0;
  double skewness_statistic = 0.0;
  double skewness_p_value = 0.0;
  // Mardia's b_{2,2} and z = (b_{2,2} - 8) / sqrt(64 / n), standard normal
  // under normality (two-sided p-value).
  double kurtosis = 0.0;
  double kurtosis_z = 0.0;
  double kurtosis_p_value = 0.0;
  // Both p-values are at least the level the caller asked for.
  bool normal = false;
};

// Mardia's tests of bivariate normality of the finite points (x_i, y_i),
// with the maximum-likelihood covariance (divisor n): d_ij = (p_i - m)' S^-1
// (p_j - m), b_{1,2} = sum_ij d_ij^3 / n^2, b_{2,2} = sum_i d_ii^2 / n.
// normal is true when both p-values are >= level. Fewer than 3 points or a
// singular covariance give NaN statistics and normal = false. Throws ApiError
// when the lengths differ or level is not in (0, 1).
NormalityTest MardiaNormality(std::span<const double> x, std::span<const double> y,
                              double level = 0.05);

// The convex hull of the points, counter-clockwise from the leftmost (then
// lowest) point, without repeating it and without collinear points on the
// edges (Andrew's monotone chain). Non-finite and repeated points are
// ignored; fewer than three distinct points are returned as they are.
std::vector<std::pair<double, double>> ConvexHull(std::vector<std::pair<double, double>> points);

}  // namespace corridor::reports
