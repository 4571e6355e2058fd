#include "reports/compare.h"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "core/common/error.h"
#include "reports/report.h"
#include "reports/statistics.h"

namespace corridor::reports {
namespace {

nlohmann::json Number(double v) {
  if (!std::isfinite(v)) return nullptr;
  return v;
}

bool StartsWith(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

RateComparison CompareRate(const std::string& name, std::uint64_t be, std::uint64_t bn,
                           std::uint64_t ce, std::uint64_t cn) {
  RateComparison r;
  r.name = name;
  r.baseline_events = be;
  r.baseline_trials = bn;
  r.candidate_events = ce;
  r.candidate_trials = cn;
  // Expected counts of the 2x2 table under the pooled rate.
  const double n = static_cast<double>(bn + cn);
  const double events = static_cast<double>(be + ce);
  const double rows[] = {static_cast<double>(bn), static_cast<double>(cn)};
  double smallest = std::numeric_limits<double>::infinity();
  for (const double row : rows) {
    smallest = std::min({smallest, row * events / n, row * (n - events) / n});
  }
  const bool fisher_fits = bn + cn < (std::uint64_t{1} << 30);
  if (smallest < 5.0 && fisher_fits) {
    r.test = "fisher-exact";
    r.result = FisherExactTest(be, bn, ce, cn);
  } else {
    r.test = "two-proportion-z";
    r.result = TwoProportionZTest(be, bn, ce, cn);
  }
  return r;
}

std::vector<double> Finite(const std::vector<double>& v) {
  std::vector<double> out;
  for (const double x : v) {
    if (!std::isnan(x)) out.push_back(x);
  }
  return out;
}

DistributionComparison CompareDistribution(const std::string& metric,
                                           const std::vector<double>& baseline,
                                           const std::vector<double>& candidate) {
  DistributionComparison d;
  d.metric = metric;
  d.direction = RegressionDirection(metric);
  const std::vector<double> b = Finite(baseline);
  const std::vector<double> c = Finite(candidate);
  const SampleSummary sb = Summarize(b, std::vector<double>{50.0});
  const SampleSummary sc = Summarize(c, std::vector<double>{50.0});
  d.baseline_count = sb.count;
  d.candidate_count = sc.count;
  d.baseline_mean = sb.mean;
  d.candidate_mean = sc.mean;
  d.baseline_median = sb.percentiles.front().value;
  d.candidate_median = sc.percentiles.front().value;
  if (b.empty() || c.empty()) return d;
  d.tested = true;
  d.ks = KsTwoSample(b, c);
  d.mann_whitney = MannWhitneyU(b, c);
  const double pairs = static_cast<double>(b.size()) * static_cast<double>(c.size());
  // U of the baseline counts pairs with baseline > candidate (ties half).
  d.probability_candidate_greater = 1.0 - d.mann_whitney.statistic / pairs;
  d.p_adjusted = d.mann_whitney.p_value;
  return d;
}

std::string G(double v) {
  if (std::isnan(v)) return "-";
  return fmt::format("{:.6g}", v);
}

}  // namespace

Direction RegressionDirection(const std::string& metric) {
  if (StartsWith(metric, "margin_")) return Direction::kHigherIsBetter;
  if (metric == "miss_distance_m" || StartsWith(metric, "peak_") || metric == "heat_load_J_m2" ||
      metric == "solver_failures" || StartsWith(metric, "solver_time_") ||
      metric == "cycles/reference_solve_s" || metric == "cycles/tracking_solve_s") {
    return Direction::kHigherIsWorse;
  }
  return Direction::kNone;
}

const char* DirectionName(Direction d) {
  switch (d) {
    case Direction::kHigherIsBetter:
      return "higher-is-better";
    case Direction::kHigherIsWorse:
      return "higher-is-worse";
    case Direction::kNone:
      return "none";
  }
  return "none";
}

std::vector<double> HolmAdjust(const std::vector<double>& p_values) {
  const std::size_t m = p_values.size();
  std::vector<std::size_t> order(m);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return p_values[a] < p_values[b]; });
  std::vector<double> adjusted(m, 1.0);
  double running = 0.0;
  for (std::size_t j = 0; j < m; ++j) {
    const double scaled = std::min(1.0, static_cast<double>(m - j) * p_values[order[j]]);
    running = std::max(running, scaled);
    adjusted[order[j]] = running;
  }
  return adjusted;
}

Comparison CompareStores(const Store& baseline, const Store& candidate,
                         const CompareOptions& options) {
  if (!(options.alpha > 0.0 && options.alpha < 1.0)) {
    throw InputError("command line", 0, "--alpha",
                     "expected a significance level strictly between 0 and 1 (for example 0.05)");
  }
  for (const Store* s : {&baseline, &candidate}) {
    if (s->trials() == 0) {
      throw InputError(s->path, 0, "/trials", "expected at least one stored trial to compare");
    }
  }
  Comparison out;
  out.baseline_path = baseline.path;
  out.candidate_path = candidate.path;
  out.alpha = options.alpha;

  auto violations = [](const Store& s, const std::string& c) {
    std::uint64_t n = 0;
    for (std::size_t i = 0; i < s.trials(); ++i) {
      if (!ConstraintHeld(s, c, i)) ++n;
    }
    return n;
  };
  for (const char* c : {"heat_rate", "dynamic_pressure", "normal_load", "all"}) {
    out.rates.push_back(CompareRate(std::string("violation_") + c, violations(baseline, c),
                                    baseline.trials(), violations(candidate, c),
                                    candidate.trials()));
  }
  out.rates.push_back(CompareRate("failed", baseline.Failed(), baseline.trials(),
                                  candidate.Failed(), candidate.trials()));

  for (const NumericColumn& b : baseline.columns) {
    if (b.name == "trial_index" || b.name == "status") continue;
    const NumericColumn* c = candidate.Find(b.name);
    if (c == nullptr) {
      out.only_in_baseline.push_back(b.name);
      continue;
    }
    out.distributions.push_back(CompareDistribution(b.name, b.values, c->values));
  }
  for (const NumericColumn& c : candidate.columns) {
    if (baseline.Find(c.name) == nullptr) out.only_in_candidate.push_back(c.name);
  }
  for (const char* name : {"reference_solve_s", "tracking_solve_s"}) {
    const NumericColumn* b = baseline.cycles ? baseline.cycles->Find(name) : nullptr;
    const NumericColumn* c = candidate.cycles ? candidate.cycles->Find(name) : nullptr;
    const std::string metric = std::string("cycles/") + name;
    if (b && c) {
      out.distributions.push_back(CompareDistribution(metric, b->values, c->values));
    } else if (b) {
      out.only_in_baseline.push_back(metric);
    } else if (c) {
      out.only_in_candidate.push_back(metric);
    }
  }

  // Holm over every gating test.
  std::vector<double> p;
  for (const RateComparison& r : out.rates) p.push_back(r.result.p_value);
  std::vector<DistributionComparison*> gated;
  for (DistributionComparison& d : out.distributions) {
    if (d.tested && d.direction != Direction::kNone) {
      gated.push_back(&d);
      p.push_back(d.mann_whitney.p_value);
    }
  }
  const std::vector<double> adjusted = HolmAdjust(p);
  for (std::size_t i = 0; i < out.rates.size(); ++i) {
    RateComparison& r = out.rates[i];
    r.p_adjusted = adjusted[i];
    r.significant = r.p_adjusted <= options.alpha;
    r.regression = r.significant && r.result.shift > 0.0;
  }
  for (std::size_t k = 0; k < gated.size(); ++k) {
    DistributionComparison& d = *gated[k];
    d.p_adjusted = adjusted[out.rates.size() + k];
    d.significant = d.p_adjusted <= options.alpha;
    const bool worse = d.direction == Direction::kHigherIsWorse
                           ? d.probability_candidate_greater > 0.5
                           : d.probability_candidate_greater < 0.5;
    d.regression = d.significant && worse;
  }
  for (DistributionComparison& d : out.distributions) {
    if (d.tested && d.direction == Direction::kNone) d.significant = d.p_adjusted <= options.alpha;
  }
  for (const RateComparison& r : out.rates) out.regressions += r.regression ? 1 : 0;
  for (const DistributionComparison& d : out.distributions) out.regressions += d.regression ? 1 : 0;
  out.differences = CampaignDifferences(baseline, candidate);
  return out;
}

namespace {

// Whether two YAML nodes hold the same data (scalars as written, maps by
// key whatever their order and style, sequences in order).
bool SameYaml(const YAML::Node& a, const YAML::Node& b) {
  if (a.Type() != b.Type()) return false;
  switch (a.Type()) {
    case YAML::NodeType::Scalar:
      return a.Scalar() == b.Scalar();
    case YAML::NodeType::Sequence:
      if (a.size() != b.size()) return false;
      for (std::size_t i = 0; i < a.size(); ++i) {
        if (!SameYaml(a[i], b[i])) return false;
      }
      return true;
    case YAML::NodeType::Map:
      if (a.size() != b.size()) return false;
      for (const auto& entry : a) {
        if (!entry.first.IsScalar()) return false;
        const YAML::Node other = b[entry.first.Scalar()];
        if (!other || !SameYaml(entry.second, other)) return false;
      }
      return true;
    default:
      return true;
  }
}

// The parsed text, or a null node when it does not parse.
YAML::Node Parse(const std::string& text) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception&) {
    return YAML::Node();
  }
}

// The block `key` of a parsed configuration (a null node when absent).
YAML::Node Block(const YAML::Node& root, const char* key) {
  if (!root.IsMap() || !root[key]) return YAML::Node();
  return root[key];
}

}  // namespace

std::vector<std::string> CampaignDifferences(const Store& baseline, const Store& candidate) {
  std::vector<std::string> out;
  const YAML::Node bc = Parse(baseline.config_yaml);
  const YAML::Node cc = Parse(candidate.config_yaml);
  if (!baseline.guidance.empty() && !candidate.guidance.empty() &&
      baseline.guidance != candidate.guidance) {
    out.push_back(fmt::format("guidance differs: baseline {}, candidate {}", baseline.guidance,
                              candidate.guidance));
  } else {
    const YAML::Node b = Block(bc, "guidance");
    const YAML::Node c = Block(cc, "guidance");
    if (b && c && !SameYaml(b, c)) {
      out.push_back("guidance settings differ (the configurations' guidance: blocks)");
    }
  }
  if (!baseline.mission_yaml.empty() && !candidate.mission_yaml.empty()) {
    const YAML::Node b = Parse(baseline.mission_yaml);
    const YAML::Node c = Parse(candidate.mission_yaml);
    const bool same = (b && c) ? SameYaml(b, c) : baseline.mission_yaml == candidate.mission_yaml;
    if (!same) out.push_back("mission differs (the stores' mission_yaml)");
  }
  if (baseline.mission_files != candidate.mission_files) {
    out.push_back("the mission's data files differ (the stores' /mission_files)");
  }
  const YAML::Node bd = Block(bc, "dispersions");
  const YAML::Node cd = Block(cc, "dispersions");
  if ((bd || cd) && !(bd && cd && SameYaml(bd, cd))) {
    out.push_back("dispersions differ (the configurations' dispersions: blocks)");
  }
  return out;
}

nlohmann::json ComparisonJson(const Comparison& c) {
  nlohmann::json j;
  j["baseline"] = c.baseline_path;
  j["candidate"] = c.candidate_path;
  j["alpha"] = c.alpha;
  j["correction"] = "holm";
  j["regressions"] = c.regressions;
  j["regressed"] = c.regressions > 0;
  j["campaign_differences"] = c.differences;
  nlohmann::json rates = nlohmann::json::object();
  for (const RateComparison& r : c.rates) {
    rates[r.name] = {{"baseline",
                      {{"events", r.baseline_events},
                       {"trials", r.baseline_trials},
                       {"rate", static_cast<double>(r.baseline_events) /
                                    static_cast<double>(r.baseline_trials)}}},
                     {"candidate",
                      {{"events", r.candidate_events},
                       {"trials", r.candidate_trials},
                       {"rate", static_cast<double>(r.candidate_events) /
                                    static_cast<double>(r.candidate_trials)}}},
                     {"shift", Number(r.result.shift)},
                     {"test", r.test},
                     {"statistic", Number(r.result.statistic)},
                     {"p_value", Number(r.result.p_value)},
                     {"p_adjusted", Number(r.p_adjusted)},
                     {"significant", r.significant},
                     {"direction", "higher-is-worse"},
                     {"regression", r.regression}};
  }
  j["rates"] = rates;
  nlohmann::json metrics = nlohmann::json::object();
  for (const DistributionComparison& d : c.distributions) {
    nlohmann::json m;
    m["direction"] = DirectionName(d.direction);
    m["baseline"] = {{"count", d.baseline_count},
                     {"mean", Number(d.baseline_mean)},
                     {"median", Number(d.baseline_median)}};
    m["candidate"] = {{"count", d.candidate_count},
                      {"mean", Number(d.candidate_mean)},
                      {"median", Number(d.candidate_median)}};
    m["tested"] = d.tested;
    if (d.tested) {
      m["shift_median"] = Number(d.mann_whitney.shift);
      m["shift_mean"] = Number(d.candidate_mean - d.baseline_mean);
      m["ks"] = {{"statistic", Number(d.ks.statistic)}, {"p_value", Number(d.ks.p_value)}};
      m["mann_whitney"] = {
          {"u_baseline", Number(d.mann_whitney.statistic)},
          {"p_value", Number(d.mann_whitney.p_value)},
          {"probability_candidate_greater", Number(d.probability_candidate_greater)}};
      m["p_adjusted"] = Number(d.p_adjusted);
    }
    m["significant"] = d.significant;
    m["regression"] = d.regression;
    metrics[d.metric] = m;
  }
  j["metrics"] = metrics;
  j["only_in_baseline"] = c.only_in_baseline;
  j["only_in_candidate"] = c.only_in_candidate;
  return j;
}

std::string ComparisonText(const Comparison& c) {
  std::string o;
  o += fmt::format("baseline   {}\ncandidate  {}\nalpha      {} (family-wise, Holm)\n\n",
                   c.baseline_path, c.candidate_path, c.alpha);
  for (const std::string& d : c.differences) {
    o += fmt::format("WARNING    not the same campaign: {}\n", d);
  }
  if (!c.differences.empty()) o += "\n";
  o += fmt::format("{:<26} {:>10} {:>10} {:>10} {:>16} {:>10} {:>10}  {}\n", "rate", "baseline",
                   "candidate", "shift", "test", "p", "p (Holm)", "verdict");
  for (const RateComparison& r : c.rates) {
    const double rb =
        static_cast<double>(r.baseline_events) / static_cast<double>(r.baseline_trials);
    const double rc =
        static_cast<double>(r.candidate_events) / static_cast<double>(r.candidate_trials);
    o += fmt::format("{:<26} {:>10} {:>10} {:>10} {:>16} {:>10} {:>10}  {}\n", r.name, G(rb), G(rc),
                     G(r.result.shift), r.test, G(r.result.p_value), G(r.p_adjusted),
                     r.regression ? "REGRESSION" : (r.significant ? "improved" : "ok"));
  }
  o += fmt::format("\n{:<26} {:>16} {:>12} {:>12} {:>12} {:>10} {:>10} {:>10}  {}\n", "metric",
                   "direction", "median b", "median c", "P(c>b)", "KS p", "MW p", "p (Holm)",
                   "verdict");
  for (const DistributionComparison& d : c.distributions) {
    std::string verdict = "-";
    if (d.tested) {
      if (d.regression) {
        verdict = "REGRESSION";
      } else if (d.significant) {
        verdict = d.direction == Direction::kNone ? "changed" : "improved";
      } else {
        verdict = "ok";
      }
    }
    const double nan = std::numeric_limits<double>::quiet_NaN();
    o += fmt::format("{:<26} {:>16} {:>12} {:>12} {:>12} {:>10} {:>10} {:>10}  {}\n", d.metric,
                     DirectionName(d.direction), G(d.baseline_median), G(d.candidate_median),
                     G(d.tested ? d.probability_candidate_greater : nan),
                     G(d.tested ? d.ks.p_value : nan), G(d.tested ? d.mann_whitney.p_value : nan),
                     G(d.tested ? d.p_adjusted : nan), verdict);
  }
  if (!c.only_in_baseline.empty()) {
    o += fmt::format("\nonly in the baseline: {}\n", fmt::join(c.only_in_baseline, ", "));
  }
  if (!c.only_in_candidate.empty()) {
    o += fmt::format("only in the candidate: {}\n", fmt::join(c.only_in_candidate, ", "));
  }
  o += fmt::format("\n{}\n", c.regressions == 0
                                 ? "no significant regression"
                                 : fmt::format("{} significant regression(s)", c.regressions));
  return o;
}

}  // namespace corridor::reports
