#pragma once
// The numbers of `corridor report`: metric summaries, constraint-satisfaction
// probabilities with Clopper-Pearson bounds, demonstration sample sizes,
// failures by reason, the worst trials, rank correlations of margins with the
// sampled inputs and the terminal footprint. ReportJson renders them in the
// shape architecture.md ("Report numbers") gives, plus documented extras
// (reports/README.md).
//
// Definitions used throughout:
//  - a trial failed when its status is not 0;
//  - constraint C held in a trial when the trial did not fail and its
//    margin_C is >= 0 (a NaN margin is not held); "all" held when the three
//    constraints held;
//  - metric statistics ignore NaN values (counted as nan_count) and include
//    every trial, failed or not, that has a value.

#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "reports/confidence.h"
#include "reports/sensitivity.h"
#include "reports/sobol_indices.h"
#include "reports/statistics.h"
#include "reports/store_reader.h"

namespace corridor::reports {

struct ReportOptions {
  // Confidence of the two-sided Clopper-Pearson intervals and of the
  // demonstration sample sizes; strictly between 0 and 1.
  double confidence = 0.95;
  // The probability a campaign should demonstrate for each constraint;
  // strictly between 0 and 1.
  double target_probability = 0.9973;
  // How many of the lowest-margin trials to list per margin.
  std::size_t worst_trials = 10;
};

struct MetricSummary {
  std::string name;
  std::string units;
  SampleSummary summary;
};

struct ConstraintResult {
  // heat_rate, dynamic_pressure, normal_load or all.
  std::string name;
  // The limit from the store (NaN for "all" or when the store lacks it).
  double limit = 0.0;
  std::uint64_t held = 0;
  std::uint64_t trials = 0;
  // held / trials (NaN when there are no trials).
  double probability = 0.0;
  // Two-sided Clopper-Pearson interval at the report's confidence.
  Interval interval;
  // One-sided Clopper-Pearson lower bound at the report's confidence: the
  // bound a "demonstrated" gate compares with the target probability.
  double lower_one_sided = 0.0;
  // True when lower_one_sided >= target probability.
  bool demonstrated = false;
  // Trials needed to demonstrate the target with no failure at all
  // (DemonstrationTrials(target, confidence, 0)).
  std::uint64_t trials_needed_no_failures = 0;
  // Trials needed with the failures observed so far, if every further trial
  // holds (DemonstrationTrials(target, confidence, trials - held)).
  std::uint64_t trials_needed = 0;
  // trials_needed - trials, or 0 when demonstrated already.
  std::uint64_t additional_trials = 0;
};

// Trials that failed with the same status and reason.
struct FailureGroup {
  std::int64_t status = 0;
  std::string reason;
  std::size_t count = 0;
  // Their trial indices, ascending (all of them).
  std::vector<std::int64_t> trials;
};

struct WorstTrial {
  std::int64_t trial_index = 0;
  double margin = 0.0;
  std::int64_t status = 0;
  // The command that reproduces the trial, e.g.
  // "corridor rerun runs/nightly.h5 --trial 17".
  std::string rerun_command;
};

struct WorstTrials {
  // The margin column, e.g. margin_heat_rate.
  std::string margin;
  // Lowest margins first; NaN margins are not listed.
  std::vector<WorstTrial> trials;
};

struct Correlation {
  std::string margin;
  std::string input;
  RankCorrelation value;
};

// The terminal footprint of the trials that did not fail, in a local
// east/north plane around the target: east_km = R (lon - lon_t) cos(lat_t),
// north_km = R (lat - lat_t), angles in radians, with R = kFootprintRadiusKm
// (a display approximation; miss_distance_m is the exact great-circle value).
// When the store has no target the plane is centred on the mean point.
struct Footprint {
  std::size_t count = 0;
  double target_latitude_deg = 0.0;
  double target_longitude_deg = 0.0;
  bool has_target = false;
  std::vector<double> east_km;
  std::vector<double> north_km;
  double mean_east_km = 0.0;
  double mean_north_km = 0.0;
  // Sample covariance (divisor count - 1) of (east, north), km^2.
  double cov_ee = 0.0;
  double cov_en = 0.0;
  double cov_nn = 0.0;
  // The covariance ellipse holding probability `probability` of a normal
  // distribution with this mean and covariance: semi-axes sqrt(chi2 * lambda)
  // with chi2 = -2 ln(1 - probability) (the 2-dof chi-square quantile) and
  // lambda the covariance eigenvalues; the major axis is orientation_deg
  // counter-clockwise from east.
  double probability = 0.9973;
  double semi_major_km = 0.0;
  double semi_minor_km = 0.0;
  double orientation_deg = 0.0;
  // Downrange (along the target heading, clockwise from north) and
  // crossrange (to the right of it) of each point, km: the east/north plane
  // rotated by the heading. Equal to north/east when the store records no
  // target heading (heading 0).
  double heading_deg = 0.0;
  std::vector<double> downrange_km;
  std::vector<double> crossrange_km;
  // Radii about the target (or the mean point) holding 50 % (CEP), 90 % and
  // 99 % of the points, km.
  std::vector<ContainmentRadius> containment;
  // Mardia's test of bivariate normality at level 0.05 (on 5000 evenly
  // spread points when there are more). The normal ellipse above describes
  // the footprint only when normality.normal; otherwise the empirical
  // contour does.
  NormalityTest normality;
  // The convex hull of the contour_probability fraction of points nearest
  // the mean in Mahalanobis distance (east_km, north_km), empty with fewer
  // than 3 such points.
  double contour_probability = 0.9;
  std::vector<std::pair<double, double>> contour_km;
};

inline constexpr double kFootprintRadiusKm = 6371.0088;

// What full lift up could do in each trial (the lift_up_margin_heat_rate and
// lift_up_range_margin_m columns, see core/guidance/guidance.h): how many
// trials had the heat-rate limit or the target practically out of reach
// whatever the guidance, and how many of the trials that broke the limit or
// missed were among them. Counts are over the trials that did not fail and
// have both lift-up values.
struct Attainability {
  std::size_t trials = 0;
  std::size_t heat_rate_out_of_reach = 0;  // lift_up_margin_heat_rate < 0
  std::size_t heat_rate_not_held = 0;      // margin_heat_rate < 0
  std::size_t heat_rate_not_held_out_of_reach = 0;
  std::size_t target_out_of_reach = 0;  // lift_up_range_margin_m < 0
  // A miss is a miss_distance_m above this.
  double miss_threshold_m = 10e3;
  std::size_t missed = 0;
  std::size_t missed_out_of_reach = 0;
};

// Standardized regression of one output (a margin or miss_distance_m) on the
// sampled inputs, linear and on ranks (sensitivity.h).
struct Sensitivity {
  std::string output;
  RegressionResult linear;
  RegressionResult rank;
};

// Monte Carlo filtering of one input by whether a constraint held (or, for
// "miss", whether miss_distance_m was at most Attainability's threshold).
struct Filtering {
  std::string outcome;  // heat_rate, dynamic_pressure, normal_load, all, miss
  std::string input;
  FilteringResult result;
};

// Variance-based (Sobol') indices of one output (a margin or
// miss_distance_m) over the usable row groups of a Saltelli design.
struct SobolOutput {
  std::string output;
  // Row groups used: complete, no failed trial, the output finite in all.
  std::size_t groups_used = 0;
  // Complete groups without a failed trial left out because the output was
  // not finite in one of their trials.
  std::size_t groups_non_finite = 0;
  SobolIndices indices;  // inputs in SobolAnalysis::inputs order
};

// The Sobol' analysis of a store whose campaign drew a Saltelli design. A
// row group (the d + 2 trials of one design row) is used only whole: a group
// with a trial not stored (the campaign stopped early) or failed (status not
// 0) is dropped, since the estimators pair every A_B^(i) trial with the A and
// B trials of its row.
struct SobolAnalysis {
  std::string design;  // "saltelli"
  std::int64_t base_samples = 0;
  std::vector<std::string> inputs;  // design columns
  std::size_t groups = 0;           // rows with at least one stored trial
  std::size_t groups_incomplete = 0;
  std::size_t groups_failed = 0;  // complete but with a failed trial
  std::vector<SobolOutput> outputs;
};

// Estimates as the campaign grew: after the first n stored trials, for each
// n in `trials`.
struct Convergence {
  std::vector<std::size_t> trials;
  struct Series {
    std::string name;           // a constraint, or "<metric> p<percent>"
    std::vector<double> value;  // P(held), or the percentile
    std::vector<double> lower;  // two-sided Clopper-Pearson (probabilities only)
    std::vector<double> upper;
  };
  std::vector<Series> probabilities;
  std::vector<Series> percentiles;
};

// One configured dispersion (the campaign's dispersions: block as written).
struct DispersionRow {
  std::string parameter;
  std::string distribution;
  // Every other field as "name = value", in file order (min, max, sd, ...).
  std::string parameters;
  std::string unit;
};

// Whether the p-th percentile of a sample of n values lies between two order
// statistics: n p / 100 >= 1 and n (1 - p / 100) >= 1. An unsupported
// percentile (the 99.865th of 24 values) is the sample's extreme value, not
// an estimate.
bool PercentileSupported(double percent, std::size_t count);

struct Report {
  ReportOptions options;
  // Store identity, copied from the store.
  std::string store_path;
  std::string corridor_version;
  std::string created_utc;
  std::int64_t seed = 0;
  std::int64_t trials_planned = 0;
  std::optional<bool> complete;
  std::string guidance;
  std::size_t trials = 0;
  std::size_t failed = 0;
  // One per numeric /trials column, by name.
  std::vector<MetricSummary> metrics;
  // One per /trials/inputs column.
  std::vector<MetricSummary> inputs;
  // One per numeric /cycles column (empty without /cycles).
  std::vector<MetricSummary> cycles;
  // heat_rate, dynamic_pressure, normal_load, all, in that order.
  std::vector<ConstraintResult> constraints;
  // By count, most frequent first.
  std::vector<FailureGroup> failures;
  std::vector<WorstTrials> worst;
  // Every margin against every input, margins in constraint order, inputs by
  // name.
  std::vector<Correlation> correlations;
  std::optional<Footprint> footprint;
  // Absent for stores without the lift-up columns (written before them).
  std::optional<Attainability> attainability;
  // The largest miss distances, largest first (margin holds miss_distance_m
  // in m); empty without the column.
  WorstTrials worst_miss;
  // Margins, then miss_distance_m, each against every input.
  std::vector<Sensitivity> sensitivity;
  // Outcomes in the order of Filtering::outcome's comment, inputs by name.
  std::vector<Filtering> filtering;
  Convergence convergence;
  // Present when the store holds a Saltelli design with at least two usable
  // row groups; otherwise sobol_note says why no index is shown.
  std::optional<SobolAnalysis> sobol;
  std::string sobol_note;
  // The campaign's dispersions as configured (empty when config_yaml has no
  // dispersions: block or it does not parse).
  std::vector<DispersionRow> dispersions;

  const MetricSummary* Metric(const std::string& name) const;
  const ConstraintResult* Constraint(const std::string& name) const;
};

// Computes the report. Throws InputError (field --confidence) when the
// confidence or target probability is not strictly between 0 and 1.
Report BuildReport(const Store& store, const ReportOptions& options = {});

// Whether `constraint` (heat_rate, dynamic_pressure, normal_load or all) held
// in row `row` of the store, by the rule at the top of this file. Throws
// ApiError for another name.
bool ConstraintHeld(const Store& store, const std::string& constraint, std::size_t row);

// The constraint result for one constraint of a store (heat_rate,
// dynamic_pressure, normal_load or all) at the given confidence and target.
ConstraintResult EvaluateConstraint(const Store& store, const std::string& constraint,
                                    double confidence, double target_probability);

// The report as JSON: the contract's keys (trials, failed, confidence,
// metrics, constraints) and the extras documented in reports/README.md.
// Non-finite numbers are written as null.
nlohmann::json ReportJson(const Report& report);

// The trial table as CSV: a header row, then one row per trial with
// trial_index, status, failure_reason, every other numeric /trials column by
// name and every input as inputs/<name>. Numbers are written with 17
// significant digits (they read back to the same double), NaN as "nan";
// failure reasons are quoted when they need it (RFC 4180).
void WriteTrialsCsv(const Store& store, std::ostream& out);

// "corridor rerun STORE --trial K", with the store path quoted for a POSIX
// shell when it needs quoting.
std::string RerunCommand(const std::string& store_path, std::int64_t trial_index);

}  // namespace corridor::reports
