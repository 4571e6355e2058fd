#include "reports/report.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>

#include "core/common/error.h"

namespace corridor::reports {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The most footprint points Mardia's test uses (report.h, Footprint).
constexpr std::size_t kMaxNormalityPoints = 5000;

// A JSON number, or null when it is not finite.
nlohmann::json Number(double v) {
  if (!std::isfinite(v)) return nullptr;
  return v;
}

std::string PercentKey(double percent) { return fmt::format("{}", percent); }

nlohmann::json SummaryJson(const MetricSummary& m) {
  nlohmann::json j;
  j["count"] = m.summary.count;
  j["mean"] = Number(m.summary.mean);
  j["std"] = Number(m.summary.std);
  j["min"] = Number(m.summary.min);
  j["max"] = Number(m.summary.max);
  nlohmann::json p = nlohmann::json::object();
  for (const Percentile& q : m.summary.percentiles) p[PercentKey(q.percent)] = Number(q.value);
  j["percentiles"] = p;
  j["nan_count"] = m.summary.nan_count;
  j["units"] = m.units;
  return j;
}

std::vector<MetricSummary> Summaries(const std::vector<NumericColumn>& columns) {
  std::vector<MetricSummary> out;
  out.reserve(columns.size());
  for (const NumericColumn& c : columns) out.push_back({c.name, c.units, Summarize(c.values)});
  return out;
}

// True when a POSIX shell would take the word as it is.
bool ShellSafe(const std::string& word) {
  if (word.empty()) return false;
  return std::all_of(word.begin(), word.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '/' ||
           c == '.' || c == '_' || c == '-' || c == '+' || c == ':' || c == ',' || c == '@' ||
           c == '%' || c == '=';
  });
}

std::string ShellQuote(const std::string& word) {
  if (ShellSafe(word)) return word;
  std::string out = "'";
  for (const char c : word) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

std::optional<Footprint> ComputeFootprint(const Store& store, double probability) {
  const NumericColumn* lat = store.Find("final_latitude_deg");
  const NumericColumn* lon = store.Find("final_longitude_deg");
  if (lat == nullptr || lon == nullptr) return std::nullopt;
  std::vector<double> la;
  std::vector<double> lo;
  for (std::size_t i = 0; i < store.trials(); ++i) {
    if (store.status[i] != 0) continue;
    if (!std::isfinite(lat->values[i]) || !std::isfinite(lon->values[i])) continue;
    la.push_back(lat->values[i]);
    lo.push_back(lon->values[i]);
  }
  if (la.empty()) return std::nullopt;
  Footprint f;
  f.count = la.size();
  f.probability = probability;
  f.has_target =
      std::isfinite(store.target_latitude_deg) && std::isfinite(store.target_longitude_deg);
  if (f.has_target) {
    f.target_latitude_deg = store.target_latitude_deg;
    f.target_longitude_deg = store.target_longitude_deg;
  } else {
    double sla = 0.0;
    double slo = 0.0;
    for (std::size_t i = 0; i < la.size(); ++i) {
      sla += la[i];
      slo += lo[i];
    }
    f.target_latitude_deg = sla / static_cast<double>(la.size());
    f.target_longitude_deg = slo / static_cast<double>(la.size());
  }
  const double rad = std::numbers::pi / 180.0;
  const double c = std::cos(f.target_latitude_deg * rad);
  for (std::size_t i = 0; i < la.size(); ++i) {
    double dlon = lo[i] - f.target_longitude_deg;
    // Take the short way round the antimeridian.
    dlon = std::remainder(dlon, 360.0);
    f.east_km.push_back(kFootprintRadiusKm * dlon * rad * c);
    f.north_km.push_back(kFootprintRadiusKm * (la[i] - f.target_latitude_deg) * rad);
  }
  const double n = static_cast<double>(f.count);
  for (std::size_t i = 0; i < f.count; ++i) {
    f.mean_east_km += f.east_km[i] / n;
    f.mean_north_km += f.north_km[i] / n;
  }
  if (f.count >= 2) {
    for (std::size_t i = 0; i < f.count; ++i) {
      const double de = f.east_km[i] - f.mean_east_km;
      const double dn = f.north_km[i] - f.mean_north_km;
      f.cov_ee += de * de;
      f.cov_en += de * dn;
      f.cov_nn += dn * dn;
    }
    f.cov_ee /= n - 1.0;
    f.cov_en /= n - 1.0;
    f.cov_nn /= n - 1.0;
  } else {
    f.cov_ee = f.cov_en = f.cov_nn = kNaN;
  }
  // Eigen-decomposition of the symmetric 2x2 covariance.
  const double tr = f.cov_ee + f.cov_nn;
  const double diff = f.cov_ee - f.cov_nn;
  const double root = std::sqrt(diff * diff / 4.0 + f.cov_en * f.cov_en);
  const double l1 = std::max(0.0, tr / 2.0 + root);
  const double l2 = std::max(0.0, tr / 2.0 - root);
  const double chi2 = -2.0 * std::log(1.0 - probability);
  f.semi_major_km = std::sqrt(chi2 * l1);
  f.semi_minor_km = std::sqrt(chi2 * l2);
  f.orientation_deg = 0.5 * std::atan2(2.0 * f.cov_en, diff) / rad;

  // Downrange along the target heading, crossrange to its right.
  f.heading_deg = std::isfinite(store.target_heading_deg) ? store.target_heading_deg : 0.0;
  const double sh = std::sin(f.heading_deg * rad);
  const double ch = std::cos(f.heading_deg * rad);
  for (std::size_t i = 0; i < f.count; ++i) {
    f.downrange_km.push_back(f.east_km[i] * sh + f.north_km[i] * ch);
    f.crossrange_km.push_back(f.east_km[i] * ch - f.north_km[i] * sh);
  }
  f.containment = ContainmentRadii(f.east_km, f.north_km, std::vector<double>{0.5, 0.9, 0.99});
  // Mardia's skewness costs n^2: above kMaxNormalityPoints the test runs on
  // an evenly spread subsample of that size.
  if (f.count <= kMaxNormalityPoints) {
    f.normality = MardiaNormality(f.east_km, f.north_km, 0.05);
  } else {
    std::vector<double> east;
    std::vector<double> north;
    for (std::size_t k = 0; k < kMaxNormalityPoints; ++k) {
      const std::size_t i = k * (f.count - 1) / (kMaxNormalityPoints - 1);
      east.push_back(f.east_km[i]);
      north.push_back(f.north_km[i]);
    }
    f.normality = MardiaNormality(east, north, 0.05);
  }
  // Empirical contour: hull of the points nearest the mean in Mahalanobis
  // distance.
  const double det = f.cov_ee * f.cov_nn - f.cov_en * f.cov_en;
  if (f.count >= 3 && det > 0.0) {
    std::vector<std::pair<double, std::size_t>> by_distance;
    for (std::size_t i = 0; i < f.count; ++i) {
      const double de = f.east_km[i] - f.mean_east_km;
      const double dn = f.north_km[i] - f.mean_north_km;
      const double d = (f.cov_nn * de * de - 2.0 * f.cov_en * de * dn + f.cov_ee * dn * dn) / det;
      by_distance.emplace_back(d, i);
    }
    std::sort(by_distance.begin(), by_distance.end());
    const auto keep =
        static_cast<std::size_t>(std::ceil(f.contour_probability * static_cast<double>(f.count)));
    std::vector<std::pair<double, double>> inner;
    for (std::size_t k = 0; k < keep && k < by_distance.size(); ++k) {
      inner.emplace_back(f.east_km[by_distance[k].second], f.north_km[by_distance[k].second]);
    }
    f.contour_km = ConvexHull(std::move(inner));
    if (f.contour_km.size() < 3) f.contour_km.clear();
  }
  return f;
}

// The dispersions: block of a campaign configuration, one row per entry.
std::vector<DispersionRow> ParseDispersions(const std::string& config_yaml) {
  std::vector<DispersionRow> rows;
  YAML::Node root;
  try {
    root = YAML::Load(config_yaml);
  } catch (const YAML::Exception&) {
    return rows;
  }
  if (!root.IsMap() || !root["dispersions"]) return rows;
  const YAML::Node d = root["dispersions"];
  auto text = [](const YAML::Node& n) {
    if (n.IsScalar()) return n.Scalar();
    YAML::Emitter e;
    e << YAML::Flow << n;
    return std::string(e.c_str());
  };
  if (!d.IsMap()) {
    rows.push_back({"(set)", text(d), "", ""});
    return rows;
  }
  for (const auto& entry : d) {
    DispersionRow r;
    r.parameter = entry.first.as<std::string>();
    const YAML::Node& v = entry.second;
    if (!v.IsMap()) {
      r.distribution = text(v);
    } else {
      for (const auto& field : v) {
        const std::string key = field.first.as<std::string>();
        if (key == "distribution") {
          r.distribution = text(field.second);
        } else if (key == "unit") {
          r.unit = text(field.second);
        } else {
          r.parameters += (r.parameters.empty() ? "" : "; ") + key + " = " + text(field.second);
        }
      }
    }
    if (r.unit.empty()) {
      const std::string& n = r.parameter;
      auto ends = [&n](const std::string& suffix) {
        return n.size() > suffix.size() &&
               n.compare(n.size() - suffix.size(), suffix.size(), suffix) == 0;
      };
      r.unit = ends("_m_s") ? "m/s" : ends("_deg") ? "deg" : ends("_m") ? "m" : "";
    }
    rows.push_back(std::move(r));
  }
  return rows;
}

// Prefix sizes at which convergence is shown: about 100 evenly spaced sizes
// from 1 to n, n included.
std::vector<std::size_t> ConvergenceSizes(std::size_t n) {
  std::vector<std::size_t> out;
  if (n == 0) return out;
  const std::size_t steps = std::min<std::size_t>(n, 100);
  for (std::size_t k = 1; k <= steps; ++k) {
    const std::size_t m = (k * n + steps - 1) / steps;
    if (out.empty() || m > out.back()) out.push_back(m);
  }
  return out;
}

// The Sobol' analysis of a Saltelli-design store (report.h), or nullopt
// with the reason in `note`.
std::optional<SobolAnalysis> AnalyseSaltelli(const Store& store, double confidence,
                                             std::string& note) {
  if (store.sampling_design.empty()) {
    note =
        "Sobol' indices are not shown: they need their own sampling design (campaign key "
        "sensitivity_design: {method: saltelli, base_samples: N}, docs/reports.md), and this "
        "campaign drew its trials as plain Monte Carlo, which has no A, B and A_B^(i) "
        "matrices to pair. The SRC/SRRC above, with their R^2, are the variance decomposition "
        "for the near-linear case.";
    return std::nullopt;
  }
  SobolAnalysis a;
  a.design = store.sampling_design;
  a.base_samples = store.design_base_samples;
  a.inputs = store.design_inputs;
  const std::size_t group_size = a.inputs.size() + 2;
  // Row -> the /trials row of each matrix (npos where not stored).
  constexpr std::size_t kMissing = static_cast<std::size_t>(-1);
  std::map<std::int64_t, std::vector<std::size_t>> groups;
  for (std::size_t r = 0; r < store.trials(); ++r) {
    auto& g = groups[store.design_row[r]];
    if (g.empty()) g.assign(group_size, kMissing);
    g[static_cast<std::size_t>(store.design_matrix[r])] = r;
  }
  a.groups = groups.size();
  std::vector<const std::vector<std::size_t>*> usable;
  for (const auto& [row, g] : groups) {
    if (std::find(g.begin(), g.end(), kMissing) != g.end()) {
      ++a.groups_incomplete;
      continue;
    }
    if (std::any_of(g.begin(), g.end(), [&](std::size_t r) { return store.status[r] != 0; })) {
      ++a.groups_failed;
      continue;
    }
    usable.push_back(&g);
  }
  std::vector<std::string> outputs;
  for (const char* c : kConstraintNames) outputs.push_back(std::string("margin_") + c);
  if (store.Find("miss_distance_m") != nullptr) outputs.push_back("miss_distance_m");
  SobolOptions options;
  options.confidence = confidence;
  for (const std::string& name : outputs) {
    const std::vector<double>& y = store.Find(name)->values;
    SaltelliOutputs f;
    f.ab.assign(a.inputs.size(), {});
    SobolOutput out;
    out.output = name;
    for (const std::vector<std::size_t>* g : usable) {
      if (!std::all_of(g->begin(), g->end(), [&](std::size_t r) { return std::isfinite(y[r]); })) {
        ++out.groups_non_finite;
        continue;
      }
      f.a.push_back(y[(*g)[0]]);
      f.b.push_back(y[(*g)[1]]);
      for (std::size_t i = 0; i < a.inputs.size(); ++i) f.ab[i].push_back(y[(*g)[2 + i]]);
    }
    out.groups_used = f.a.size();
    if (out.groups_used < 2) continue;
    out.indices = EstimateSobolIndices(f, options);
    a.outputs.push_back(std::move(out));
  }
  if (a.outputs.empty()) {
    note = fmt::format(
        "Sobol' indices are not shown: the store holds a Saltelli design, but fewer than two "
        "of its {} row groups are complete without a failed trial ({} incomplete, {} with a "
        "failed trial).",
        a.groups, a.groups_incomplete, a.groups_failed);
    return std::nullopt;
  }
  return a;
}

}  // namespace

bool ConstraintHeld(const Store& store, const std::string& constraint, std::size_t row) {
  if (store.status[row] != 0) return false;
  if (constraint == "all") {
    for (const char* c : kConstraintNames) {
      if (!ConstraintHeld(store, c, row)) return false;
    }
    return true;
  }
  const NumericColumn* margin = store.Find("margin_" + constraint);
  if (margin == nullptr) throw ApiError("constraint_held: unknown constraint " + constraint);
  return margin->values[row] >= 0.0;  // false for NaN
}

bool PercentileSupported(double percent, std::size_t count) {
  const double n = static_cast<double>(count);
  return n * percent / 100.0 >= 1.0 && n * (1.0 - percent / 100.0) >= 1.0;
}

const MetricSummary* Report::Metric(const std::string& name) const {
  for (const MetricSummary& m : metrics) {
    if (m.name == name) return &m;
  }
  return nullptr;
}

const ConstraintResult* Report::Constraint(const std::string& name) const {
  for (const ConstraintResult& c : constraints) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

std::string RerunCommand(const std::string& store_path, std::int64_t trial_index) {
  return fmt::format("corridor rerun {} --trial {}", ShellQuote(store_path), trial_index);
}

ConstraintResult EvaluateConstraint(const Store& store, const std::string& constraint,
                                    double confidence, double target_probability) {
  ConstraintResult r;
  r.name = constraint;
  r.limit = store.Limit(constraint);
  r.trials = store.trials();
  for (std::size_t i = 0; i < store.trials(); ++i) {
    if (ConstraintHeld(store, constraint, i)) ++r.held;
  }
  const std::uint64_t not_held = r.trials - r.held;
  if (r.trials > 0) {
    r.probability = static_cast<double>(r.held) / static_cast<double>(r.trials);
    r.interval = ClopperPearson(r.held, r.trials, confidence);
    r.lower_one_sided = ClopperPearsonLower(r.held, r.trials, confidence);
  } else {
    r.probability = kNaN;
    r.interval = {0.0, 1.0};
    r.lower_one_sided = 0.0;
  }
  r.demonstrated = r.trials > 0 && r.lower_one_sided >= target_probability;
  r.trials_needed_no_failures = DemonstrationTrials(target_probability, confidence, 0);
  r.trials_needed = DemonstrationTrials(target_probability, confidence, not_held);
  r.additional_trials = AdditionalTrials(r.trials, not_held, target_probability, confidence);
  return r;
}

Report BuildReport(const Store& store, const ReportOptions& options) {
  if (!(options.confidence > 0.0 && options.confidence < 1.0)) {
    throw InputError("command line", 0, "--confidence",
                     "expected a confidence strictly between 0 and 1 (for example 0.95)");
  }
  if (!(options.target_probability > 0.0 && options.target_probability < 1.0)) {
    throw InputError("command line", 0, "--target",
                     "expected a target probability strictly between 0 and 1 (for example 0.9973)");
  }
  Report report;
  report.options = options;
  report.store_path = store.path;
  report.corridor_version = store.corridor_version;
  report.created_utc = store.created_utc;
  report.seed = store.seed;
  report.trials_planned = store.trials_planned;
  report.complete = store.complete;
  report.guidance = store.guidance;
  report.trials = store.trials();
  report.failed = store.Failed();
  report.metrics = Summaries(store.columns);
  report.inputs = Summaries(store.inputs);
  if (store.cycles) report.cycles = Summaries(store.cycles->numeric);

  for (const char* c : kConstraintNames) {
    report.constraints.push_back(
        EvaluateConstraint(store, c, options.confidence, options.target_probability));
  }
  report.constraints.push_back(
      EvaluateConstraint(store, "all", options.confidence, options.target_probability));

  // Failures grouped by status and reason.
  std::map<std::pair<std::int64_t, std::string>, FailureGroup> groups;
  for (std::size_t i = 0; i < store.trials(); ++i) {
    if (store.status[i] == 0) continue;
    FailureGroup& g = groups[{store.status[i], store.failure_reason[i]}];
    g.status = store.status[i];
    g.reason = store.failure_reason[i];
    ++g.count;
    g.trials.push_back(store.trial_index[i]);
  }
  for (auto& entry : groups) {
    std::sort(entry.second.trials.begin(), entry.second.trials.end());
    report.failures.push_back(std::move(entry.second));
  }
  std::stable_sort(report.failures.begin(), report.failures.end(),
                   [](const FailureGroup& a, const FailureGroup& b) { return a.count > b.count; });

  // Worst trials per margin.
  for (const char* c : kConstraintNames) {
    const std::string name = std::string("margin_") + c;
    const NumericColumn* margin = store.Find(name);
    std::vector<std::size_t> rows;
    for (std::size_t i = 0; i < store.trials(); ++i) {
      if (!std::isnan(margin->values[i])) rows.push_back(i);
    }
    std::stable_sort(rows.begin(), rows.end(), [&](std::size_t a, std::size_t b) {
      return margin->values[a] < margin->values[b];
    });
    WorstTrials w;
    w.margin = name;
    for (std::size_t k = 0; k < rows.size() && k < options.worst_trials; ++k) {
      const std::size_t i = rows[k];
      w.trials.push_back({store.trial_index[i], margin->values[i], store.status[i],
                          RerunCommand(store.path, store.trial_index[i])});
    }
    report.worst.push_back(std::move(w));
  }

  // Rank correlation of each margin with each input.
  for (const char* c : kConstraintNames) {
    const std::string name = std::string("margin_") + c;
    const NumericColumn* margin = store.Find(name);
    for (const NumericColumn& input : store.inputs) {
      report.correlations.push_back({name, input.name, Spearman(margin->values, input.values)});
    }
  }

  report.footprint = ComputeFootprint(store, 0.9973);

  const NumericColumn* heat_bound = store.Find("lift_up_margin_heat_rate");
  const NumericColumn* range_bound = store.Find("lift_up_range_margin_m");
  const NumericColumn* heat = store.Find("margin_heat_rate");
  const NumericColumn* miss = store.Find("miss_distance_m");
  if (heat_bound != nullptr && range_bound != nullptr && heat != nullptr && miss != nullptr) {
    Attainability a;
    for (std::size_t i = 0; i < store.trials(); ++i) {
      if (store.status[i] != 0 || std::isnan(heat_bound->values[i]) ||
          std::isnan(range_bound->values[i])) {
        continue;
      }
      ++a.trials;
      const bool heat_out = heat_bound->values[i] < 0.0;
      const bool range_out = range_bound->values[i] < 0.0;
      a.heat_rate_out_of_reach += heat_out ? 1 : 0;
      a.target_out_of_reach += range_out ? 1 : 0;
      if (!(heat->values[i] >= 0.0)) {
        ++a.heat_rate_not_held;
        a.heat_rate_not_held_out_of_reach += heat_out ? 1 : 0;
      }
      if (!(miss->values[i] <= a.miss_threshold_m)) {
        ++a.missed;
        a.missed_out_of_reach += range_out ? 1 : 0;
      }
    }
    report.attainability = a;
  }

  // Worst trials by miss distance.
  if (miss != nullptr) {
    std::vector<std::size_t> rows;
    for (std::size_t i = 0; i < store.trials(); ++i) {
      if (!std::isnan(miss->values[i])) rows.push_back(i);
    }
    std::stable_sort(rows.begin(), rows.end(), [&](std::size_t a, std::size_t b) {
      return miss->values[a] > miss->values[b];
    });
    report.worst_miss.margin = "miss_distance_m";
    for (std::size_t k = 0; k < rows.size() && k < options.worst_trials; ++k) {
      const std::size_t i = rows[k];
      report.worst_miss.trials.push_back({store.trial_index[i], miss->values[i], store.status[i],
                                          RerunCommand(store.path, store.trial_index[i])});
    }
  }

  // Sensitivity: regression on the inputs, and Monte Carlo filtering.
  if (!store.inputs.empty()) {
    std::vector<std::span<const double>> x;
    for (const NumericColumn& input : store.inputs) x.emplace_back(input.values);
    std::vector<std::string> outputs;
    for (const char* c : kConstraintNames) outputs.push_back(std::string("margin_") + c);
    if (miss != nullptr) outputs.push_back("miss_distance_m");
    for (const std::string& name : outputs) {
      const NumericColumn* y = store.Find(name);
      report.sensitivity.push_back({name, StandardizedRegression(y->values, x, false),
                                    StandardizedRegression(y->values, x, true)});
    }
    std::vector<std::string> outcomes(std::begin(kConstraintNames), std::end(kConstraintNames));
    outcomes.push_back("all");
    if (miss != nullptr) outcomes.push_back("miss");
    for (const std::string& outcome : outcomes) {
      std::vector<bool> held(store.trials());
      for (std::size_t i = 0; i < store.trials(); ++i) {
        held[i] = outcome == "miss" ? (store.status[i] == 0 &&
                                       miss->values[i] <= Attainability{}.miss_threshold_m)
                                    : ConstraintHeld(store, outcome, i);
      }
      for (const NumericColumn& input : store.inputs) {
        report.filtering.push_back({outcome, input.name, MonteCarloFiltering(input.values, held)});
      }
    }
  }

  report.sobol = AnalyseSaltelli(store, options.confidence, report.sobol_note);

  // Convergence of the probabilities and of key percentiles.
  {
    Convergence& cv = report.convergence;
    cv.trials = ConvergenceSizes(store.trials());
    std::vector<std::string> names(std::begin(kConstraintNames), std::end(kConstraintNames));
    names.push_back("all");
    for (const std::string& name : names) {
      Convergence::Series series;
      series.name = name;
      std::size_t held = 0;
      std::size_t row = 0;
      for (const std::size_t n : cv.trials) {
        for (; row < n; ++row) held += ConstraintHeld(store, name, row) ? 1u : 0u;
        const Interval ci = ClopperPearson(held, n, options.confidence);
        series.value.push_back(static_cast<double>(held) / static_cast<double>(n));
        series.lower.push_back(ci.lower);
        series.upper.push_back(ci.upper);
      }
      cv.probabilities.push_back(std::move(series));
    }
    std::vector<std::pair<std::string, double>> keys;
    if (miss != nullptr) {
      keys.emplace_back("miss_distance_m", 50.0);
      keys.emplace_back("miss_distance_m", 99.0);
    }
    for (const char* c : kConstraintNames) keys.emplace_back(std::string("margin_") + c, 1.0);
    for (const auto& [metric, percent] : keys) {
      const NumericColumn* column = store.Find(metric);
      Convergence::Series series;
      series.name = fmt::format("{} p{}", metric, percent);
      for (const std::size_t n : cv.trials) {
        std::vector<double> prefix;
        for (std::size_t i = 0; i < n; ++i) {
          if (!std::isnan(column->values[i])) prefix.push_back(column->values[i]);
        }
        series.value.push_back(
            prefix.empty() ? kNaN : Percentiles(prefix, std::vector<double>{percent}).front());
      }
      cv.percentiles.push_back(std::move(series));
    }
  }
  report.dispersions = ParseDispersions(store.config_yaml);
  return report;
}

nlohmann::json ReportJson(const Report& report) {
  nlohmann::json j;
  j["trials"] = report.trials;
  j["failed"] = report.failed;
  j["confidence"] = report.options.confidence;
  j["target_probability"] = report.options.target_probability;

  nlohmann::json store;
  store["path"] = report.store_path;
  store["corridor_version"] = report.corridor_version;
  store["created_utc"] = report.created_utc;
  store["seed"] = report.seed;
  store["trials_planned"] = report.trials_planned;
  store["complete"] = report.complete ? nlohmann::json(*report.complete) : nlohmann::json();
  store["guidance"] = report.guidance;
  j["store"] = store;

  nlohmann::json metrics = nlohmann::json::object();
  for (const MetricSummary& m : report.metrics) metrics[m.name] = SummaryJson(m);
  j["metrics"] = metrics;

  nlohmann::json constraints = nlohmann::json::object();
  for (const ConstraintResult& c : report.constraints) {
    nlohmann::json cj;
    cj["held"] = c.held;
    cj["trials"] = c.trials;
    cj["probability"] = Number(c.probability);
    cj["lower"] = Number(c.interval.lower);
    cj["upper"] = Number(c.interval.upper);
    cj["limit"] = Number(c.limit);
    cj["demonstration"] = {{"target", report.options.target_probability},
                           {"confidence", report.options.confidence},
                           {"lower_one_sided", Number(c.lower_one_sided)},
                           {"demonstrated", c.demonstrated},
                           {"trials_needed_no_failures", c.trials_needed_no_failures},
                           {"trials_needed", c.trials_needed},
                           {"additional_trials", c.additional_trials}};
    constraints[c.name] = cj;
  }
  j["constraints"] = constraints;

  nlohmann::json inputs = nlohmann::json::object();
  for (const MetricSummary& m : report.inputs) inputs[m.name] = SummaryJson(m);
  j["inputs"] = inputs;
  nlohmann::json cycles = nlohmann::json::object();
  for (const MetricSummary& m : report.cycles) cycles[m.name] = SummaryJson(m);
  j["cycles"] = cycles;

  nlohmann::json failures = nlohmann::json::array();
  for (const FailureGroup& g : report.failures) {
    failures.push_back(
        {{"status", g.status}, {"reason", g.reason}, {"count", g.count}, {"trials", g.trials}});
  }
  j["failures"] = failures;

  nlohmann::json worst = nlohmann::json::object();
  for (const WorstTrials& w : report.worst) {
    nlohmann::json list = nlohmann::json::array();
    for (const WorstTrial& t : w.trials) {
      list.push_back({{"trial_index", t.trial_index},
                      {"margin", Number(t.margin)},
                      {"status", t.status},
                      {"rerun", t.rerun_command}});
    }
    worst[w.margin] = list;
  }
  j["worst_trials"] = worst;

  nlohmann::json correlations = nlohmann::json::object();
  for (const Correlation& c : report.correlations) {
    correlations[c.margin][c.input] = {{"rho", Number(c.value.rho)},
                                       {"p_value", Number(c.value.p_value)},
                                       {"count", c.value.count}};
  }
  j["correlations"] = correlations;

  if (report.footprint) {
    const Footprint& f = *report.footprint;
    j["footprint"] = {{"count", f.count},
                      {"target_latitude_deg", Number(f.target_latitude_deg)},
                      {"target_longitude_deg", Number(f.target_longitude_deg)},
                      {"centred_on_target", f.has_target},
                      {"mean_east_km", Number(f.mean_east_km)},
                      {"mean_north_km", Number(f.mean_north_km)},
                      {"cov_east_east_km2", Number(f.cov_ee)},
                      {"cov_east_north_km2", Number(f.cov_en)},
                      {"cov_north_north_km2", Number(f.cov_nn)},
                      {"ellipse_probability", f.probability},
                      {"semi_major_km", Number(f.semi_major_km)},
                      {"semi_minor_km", Number(f.semi_minor_km)},
                      {"orientation_deg", Number(f.orientation_deg)}};
  } else {
    j["footprint"] = nullptr;
  }
  if (report.attainability) {
    const Attainability& a = *report.attainability;
    j["attainability"] = {{"trials", a.trials},
                          {"heat_rate_out_of_reach", a.heat_rate_out_of_reach},
                          {"heat_rate_not_held", a.heat_rate_not_held},
                          {"heat_rate_not_held_out_of_reach", a.heat_rate_not_held_out_of_reach},
                          {"target_out_of_reach", a.target_out_of_reach},
                          {"miss_threshold_m", a.miss_threshold_m},
                          {"missed", a.missed},
                          {"missed_out_of_reach", a.missed_out_of_reach}};
  } else {
    j["attainability"] = nullptr;
  }

  if (report.footprint) {
    const Footprint& f = *report.footprint;
    nlohmann::json radii = nlohmann::json::array();
    for (const ContainmentRadius& c : f.containment) {
      radii.push_back({{"probability", c.probability},
                       {"radius_km", Number(c.radius)},
                       {"supported", c.supported}});
    }
    j["footprint"]["heading_deg"] = Number(f.heading_deg);
    j["footprint"]["containment"] = radii;
    j["footprint"]["cep_km"] =
        f.containment.empty() ? nlohmann::json() : Number(f.containment[0].radius);
    j["footprint"]["normality"] = {{"test", "mardia"},
                                   {"count", f.normality.count},
                                   {"skewness", Number(f.normality.skewness)},
                                   {"skewness_statistic", Number(f.normality.skewness_statistic)},
                                   {"skewness_p_value", Number(f.normality.skewness_p_value)},
                                   {"kurtosis", Number(f.normality.kurtosis)},
                                   {"kurtosis_z", Number(f.normality.kurtosis_z)},
                                   {"kurtosis_p_value", Number(f.normality.kurtosis_p_value)},
                                   {"normal", f.normality.normal}};
    j["footprint"]["contour_probability"] = f.contour_probability;
  }

  {
    nlohmann::json list = nlohmann::json::array();
    for (const WorstTrial& t : report.worst_miss.trials) {
      list.push_back({{"trial_index", t.trial_index},
                      {"miss_distance_m", Number(t.margin)},
                      {"status", t.status},
                      {"rerun", t.rerun_command}});
    }
    j["worst_trials_by_miss"] = list;
  }

  nlohmann::json sensitivity = nlohmann::json::object();
  for (const Sensitivity& s : report.sensitivity) {
    nlohmann::json src = nlohmann::json::object();
    nlohmann::json srrc = nlohmann::json::object();
    for (std::size_t i = 0; i < report.inputs.size() && i < s.linear.coefficients.size(); ++i) {
      src[report.inputs[i].name] = Number(s.linear.coefficients[i]);
      srrc[report.inputs[i].name] = Number(s.rank.coefficients[i]);
    }
    sensitivity[s.output] = {{"src", src},
                             {"src_r_squared", Number(s.linear.r_squared)},
                             {"srrc", srrc},
                             {"srrc_r_squared", Number(s.rank.r_squared)},
                             {"count", s.linear.count}};
  }
  j["sensitivity"] = sensitivity;

  if (report.sobol) {
    const SobolAnalysis& a = *report.sobol;
    const auto indices = [&](const std::vector<SobolIndex>& v) {
      nlohmann::json o = nlohmann::json::object();
      for (std::size_t i = 0; i < a.inputs.size() && i < v.size(); ++i) {
        o[a.inputs[i]] = {{"estimate", Number(v[i].estimate)},
                          {"lower", Number(v[i].lower)},
                          {"upper", Number(v[i].upper)}};
      }
      return o;
    };
    nlohmann::json outputs = nlohmann::json::object();
    for (const SobolOutput& o : a.outputs) {
      outputs[o.output] = {{"groups_used", o.groups_used},
                           {"groups_non_finite", o.groups_non_finite},
                           {"variance", Number(o.indices.variance)},
                           {"first_order", indices(o.indices.first_order)},
                           {"total", indices(o.indices.total)}};
    }
    j["sobol"] = {{"design", a.design},
                  {"base_samples", a.base_samples},
                  {"inputs", a.inputs},
                  {"groups", a.groups},
                  {"groups_incomplete", a.groups_incomplete},
                  {"groups_failed", a.groups_failed},
                  {"confidence", report.options.confidence},
                  {"outputs", outputs}};
  } else {
    j["sobol"] = nullptr;
    j["sobol_note"] = report.sobol_note;
  }

  nlohmann::json filtering = nlohmann::json::object();
  for (const Filtering& f : report.filtering) {
    filtering[f.outcome][f.input] = {{"held", f.result.held},
                                     {"broke", f.result.broke},
                                     {"ks_distance", Number(f.result.ks.statistic)},
                                     {"p_value", Number(f.result.ks.p_value)},
                                     {"median_shift", Number(f.result.ks.shift)}};
  }
  j["filtering"] = filtering;

  {
    nlohmann::json cv;
    cv["trials"] = report.convergence.trials;
    nlohmann::json probabilities = nlohmann::json::object();
    for (const Convergence::Series& s : report.convergence.probabilities) {
      probabilities[s.name] = {{"value", s.value}, {"lower", s.lower}, {"upper", s.upper}};
    }
    cv["probabilities"] = probabilities;
    nlohmann::json percentiles_json = nlohmann::json::object();
    for (const Convergence::Series& s : report.convergence.percentiles) {
      nlohmann::json values = nlohmann::json::array();
      for (const double v : s.value) values.push_back(Number(v));
      percentiles_json[s.name] = values;
    }
    cv["percentiles"] = percentiles_json;
    j["convergence"] = cv;
  }

  nlohmann::json dispersions = nlohmann::json::array();
  for (const DispersionRow& d : report.dispersions) {
    dispersions.push_back({{"parameter", d.parameter},
                           {"distribution", d.distribution},
                           {"parameters", d.parameters},
                           {"unit", d.unit}});
  }
  j["dispersions"] = dispersions;
  return j;
}

namespace {

std::string CsvNumber(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return fmt::format("{:.17g}", v);
}

std::string CsvText(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

}  // namespace

void WriteTrialsCsv(const Store& store, std::ostream& out) {
  std::vector<const NumericColumn*> numeric;
  for (const NumericColumn& c : store.columns) {
    if (c.name != "trial_index" && c.name != "status") numeric.push_back(&c);
  }
  out << "trial_index,status,failure_reason";
  for (const NumericColumn* c : numeric) out << ',' << CsvText(c->name);
  for (const NumericColumn& c : store.inputs) out << ',' << CsvText("inputs/" + c.name);
  out << '\n';
  for (std::size_t i = 0; i < store.trials(); ++i) {
    out << store.trial_index[i] << ',' << store.status[i] << ','
        << CsvText(store.failure_reason[i]);
    for (const NumericColumn* c : numeric) out << ',' << CsvNumber(c->values[i]);
    for (const NumericColumn& c : store.inputs) out << ',' << CsvNumber(c.values[i]);
    out << '\n';
  }
}

}  // namespace corridor::reports
