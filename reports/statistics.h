#pragma once
// Descriptive statistics of one Monte Carlo sample: summary numbers,
// percentiles, ranks, rank correlation, the empirical CDF and histograms.
//
// Every function here is a pure computation on its arguments. NaN marks a
// missing value (for example a trial that failed before the quantity could be
// measured): NaNs are excluded from every statistic and, where a result has a
// place for it, counted separately. Infinities are ordinary, ordered values;
// arithmetic involving them follows IEEE rules. Calls that break a documented
// precondition throw corridor::ApiError.

#include <array>
#include <cstddef>
#include <span>
#include <vector>

namespace corridor::reports {

// The percentiles every report lists for every metric (architecture.md,
// "Report numbers"). 99.865 is the one-sided three-sigma point.
inline constexpr std::array<double, 6> kReportPercentiles{1.0, 5.0, 50.0, 95.0, 99.0, 99.865};

// One requested percentile (0..100) and its value.
struct Percentile {
  double percent = 0.0;
  double value = 0.0;
};

// Summary of a sample. count is the number of values that are not NaN and
// nan_count the number that are. mean, min and max are NaN when count is 0;
// std is the sample standard deviation (divisor count - 1) and is NaN when
// count < 2. percentiles holds one entry per requested percent, in the order
// requested, each NaN when count is 0. A sample holding infinities has that
// infinity as its mean (NaN if it holds both signs) and a NaN std; min, max
// and percentiles treat infinities as ordinary ordered values.
struct SampleSummary {
  std::size_t count = 0;
  std::size_t nan_count = 0;
  double mean = 0.0;
  double std = 0.0;
  double min = 0.0;
  double max = 0.0;
  std::vector<Percentile> percentiles;
};

// Summarizes values, ignoring NaNs. The mean and standard deviation use a
// corrected two-pass algorithm, so that a large common offset does not cost
// precision. Percentiles are as PercentileOfSorted below. An empty sample
// (or one that is all NaN) is allowed and gives count 0. Throws ApiError if a
// requested percent is outside [0, 100] or NaN.
SampleSummary Summarize(std::span<const double> values,
                        std::span<const double> percents = kReportPercentiles);

// The percent-th percentile (percent in [0, 100]) of values that are already
// sorted in non-decreasing order and contain no NaN, interpolating linearly
// between order statistics. This is numpy's default, np.percentile(x, percent)
// with method="linear": with n values x[0..n-1], the virtual index is
// h = (n - 1) * percent / 100, and the result lies between x[floor(h)] and
// x[floor(h) + 1] at fraction h - floor(h). Throws ApiError if sorted is empty
// or percent is outside [0, 100]. The sort order is the caller's contract and
// is not checked.
double PercentileOfSorted(std::span<const double> sorted, double percent);

// The percentiles of values at each of percents, ignoring NaNs; equal to
// np.nanpercentile(values, percents). Throws ApiError if no value is non-NaN
// or a percent is outside [0, 100].
std::vector<double> Percentiles(std::span<const double> values, std::span<const double> percents);

// The Median (50th percentile) of values, ignoring NaNs. Throws ApiError if no
// value is non-NaN.
double Median(std::span<const double> values);

// Ranks 1..n of values, ties receiving the average of the ranks they span
// (scipy.stats.rankdata(values, method="average")). Throws ApiError if a value
// is NaN, because NaN has no rank.
std::vector<double> AverageRanks(std::span<const double> values);

// Spearman rank correlation of paired samples and its two-sided p-value.
// Pairs where either value is NaN are dropped first; count is the number of
// pairs kept. rho is the Pearson correlation of the average ranks. The p-value
// uses the t approximation t = rho * sqrt((count - 2) / (1 - rho^2)) with
// count - 2 degrees of freedom, as scipy.stats.spearmanr(x, y) does for the
// kept pairs; it is 0 when |rho| = 1. rho and p_value are NaN when count < 2
// or when either kept sample is constant; p_value is NaN when count = 2.
struct RankCorrelation {
  double rho = 0.0;
  double p_value = 0.0;
  std::size_t count = 0;
};

// Throws ApiError if x and y differ in length.
RankCorrelation Spearman(std::span<const double> x, std::span<const double> y);

// Empirical cumulative distribution function of a sample without its NaNs.
// values holds the distinct sample values in increasing order and
// probabilities[i] the fraction of the count values that are <= values[i], so
// the last probability is 1. Both are empty when count is 0.
struct EmpiricalCdf {
  std::vector<double> values;
  std::vector<double> probabilities;
  std::size_t count = 0;
  std::size_t nan_count = 0;

  // The fraction of the sample that is <= x: 0 below the smallest value, 1
  // from the largest on. Throws ApiError if the sample is empty or x is NaN.
  double operator()(double x) const;
};

EmpiricalCdf MakeEmpiricalCdf(std::span<const double> values);

// A histogram: edges has one more entry than counts; bin i holds the values v
// with edges[i] <= v < edges[i + 1], except that the last bin also holds
// v == edges.back(), as numpy.histogram does. nan_count counts NaNs and
// outside counts the non-NaN values outside [edges.front(), edges.back()];
// neither is in any bin.
struct Histogram {
  std::vector<double> edges;
  std::vector<std::size_t> counts;
  std::size_t nan_count = 0;
  std::size_t outside = 0;
};

// A histogram with bins equal-width bins spanning the non-NaN values, as
// numpy.histogram(values[~isnan(values)], bins=bins): the edges run from the
// minimum to the maximum (widened by 0.5 on each side when they are equal,
// and [0, 1] when there are no values), edge i being min + i * (max - min) /
// bins and the last edge exactly max. Throws ApiError if bins is 0 or a
// non-NaN value is infinite (an infinite range has no equal-width bins).
Histogram MakeHistogram(std::span<const double> values, std::size_t bins);

// A histogram over caller-chosen edges, as numpy.histogram(values, bins=edges)
// for the non-NaN values. Throws ApiError unless there are at least two edges,
// all finite and strictly increasing.
Histogram MakeHistogram(std::span<const double> values, std::span<const double> edges);

}  // namespace corridor::reports
