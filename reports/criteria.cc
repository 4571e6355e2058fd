#include "reports/criteria.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <limits>

#include "core/common/config_node.h"
#include "core/common/error.h"
#include "reports/confidence.h"
#include "reports/html.h"
#include "reports/report.h"
#include "reports/statistics.h"

namespace corridor::reports {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const std::vector<std::string> kConstraintChoices{"heat_rate", "dynamic_pressure", "normal_load",
                                                  "all"};

// The percent of a "pN" statistic, or nothing when the text is not of that
// form with N a number in [0, 100].
std::optional<double> PercentOf(const std::string& statistic) {
  if (statistic.size() < 2 || statistic[0] != 'p') return std::nullopt;
  const std::string number = statistic.substr(1);
  char* end = nullptr;
  const double v = std::strtod(number.c_str(), &end);
  if (end == number.c_str() || *end != '\0' || !(v >= 0.0 && v <= 100.0)) return std::nullopt;
  return v;
}

bool KnownStatistic(const std::string& s) {
  static const std::vector<std::string> names{"mean", "std",   "min",    "max",
                                              "sum",  "count", "nonzero"};
  return std::find(names.begin(), names.end(), s) != names.end() || PercentOf(s).has_value();
}

std::string G(double v) { return fmt::format("{:.10g}", v); }

Criterion ParseCriterion(const ConfigNode& node, double default_confidence) {
  node.ExpectMap();
  Criterion c;
  c.line = node.line();
  const bool is_probability = node.Has("constraint");
  const bool is_statistic = node.Has("metric");
  if (is_probability == is_statistic) {
    node.Fail(
        "expected exactly one of 'constraint' (a probability criterion) or 'metric' (a "
        "statistic criterion)");
  }
  if (is_probability) {
    node.ExpectOnly({"name", "description", "constraint", "probability_at_least", "confidence"});
    c.kind = Criterion::Kind::kProbability;
    c.constraint = node.GetEnum("constraint", kConstraintChoices);
    if (!node.Has("probability_at_least")) {
      node.FailAt("probability_at_least",
                  "required field is missing: the probability the one-sided lower bound must "
                  "reach, for example 0.9973");
    }
    c.probability_at_least = node.GetDouble("probability_at_least");
    if (!(c.probability_at_least > 0.0 && c.probability_at_least < 1.0)) {
      node.FailAt("probability_at_least", "expected a probability strictly between 0 and 1");
    }
    c.confidence = node.GetDouble("confidence", default_confidence);
    if (!(c.confidence > 0.0 && c.confidence < 1.0)) {
      node.FailAt("confidence", "expected a confidence strictly between 0 and 1");
    }
    c.name =
        node.GetString("name", fmt::format("P({} held) >= {} at {} % confidence", c.constraint,
                                           G(c.probability_at_least), G(100.0 * c.confidence)));
  } else {
    node.ExpectOnly({"name", "description", "metric", "statistic", "at_most", "at_least"});
    c.kind = Criterion::Kind::kStatistic;
    c.metric = node.GetString("metric");
    if (c.metric.empty()) node.FailAt("metric", "expected a metric name");
    c.statistic = node.GetString("statistic");
    if (!KnownStatistic(c.statistic)) {
      node.FailAt("statistic",
                  fmt::format("expected one of mean, std, min, max, sum, count, nonzero or pN "
                              "with N a percent in [0, 100] (p99.865), found '{}'",
                              c.statistic));
    }
    if (node.Has("at_most")) c.at_most = node.GetDouble("at_most");
    if (node.Has("at_least")) c.at_least = node.GetDouble("at_least");
    if (!c.at_most && !c.at_least) node.Fail("expected a bound: at_most, at_least or both");
    if (c.at_most && c.at_least && *c.at_least > *c.at_most) {
      node.FailAt("at_least", "expected at_least <= at_most");
    }
    std::string bound;
    if (c.at_most && c.at_least) {
      bound = fmt::format("in [{}, {}]", G(*c.at_least), G(*c.at_most));
    } else if (c.at_most) {
      bound = fmt::format("<= {}", G(*c.at_most));
    } else {
      bound = fmt::format(">= {}", G(*c.at_least));
    }
    c.name = node.GetString("name", fmt::format("{}({}) {}", c.statistic, c.metric, bound));
  }
  if (c.name.empty()) node.FailAt("name", "expected a non-empty name");
  return c;
}

Criteria Parse(const ConfigNode& root) {
  root.ExpectOnly({"confidence", "criteria", "description"});
  Criteria out;
  out.source = root.source();
  const double confidence = root.GetDouble("confidence", 0.95);
  if (!(confidence > 0.0 && confidence < 1.0)) {
    root.FailAt("confidence", "expected a confidence strictly between 0 and 1");
  }
  const ConfigNode list = root.Child("criteria");
  if (!list.IsSequence() || list.size() == 0) {
    list.Fail("expected a non-empty list of criteria");
  }
  for (const ConfigNode& item : list.Elements())
    out.items.push_back(ParseCriterion(item, confidence));
  for (std::size_t i = 0; i < out.items.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (out.items[i].name == out.items[j].name) {
        throw InputError(out.source, out.items[i].line, fmt::format("criteria[{}].name", i),
                         fmt::format("expected a name unique in the file; '{}' is also on line {}",
                                     out.items[i].name, out.items[j].line));
      }
    }
  }
  return out;
}

double Statistic(const std::string& statistic, const std::vector<double>& values,
                 std::size_t& count) {
  std::vector<double> v;
  for (const double x : values) {
    if (!std::isnan(x)) v.push_back(x);
  }
  count = v.size();
  if (statistic == "count") return static_cast<double>(v.size());
  if (statistic == "sum") {
    double s = 0.0;
    for (const double x : v) s += x;
    return s;
  }
  if (statistic == "nonzero") {
    return static_cast<double>(
        std::count_if(v.begin(), v.end(), [](double x) { return x != 0.0; }));
  }
  if (v.empty()) return kNaN;
  if (const auto percent = PercentOf(statistic)) {
    return Percentiles(v, std::vector<double>{*percent}).front();
  }
  const SampleSummary s = Summarize(v, std::vector<double>{});
  if (statistic == "mean") return s.mean;
  if (statistic == "std") return s.std;
  if (statistic == "min") return s.min;
  return s.max;
}

}  // namespace

Criteria LoadCriteria(const std::string& path) { return Parse(ConfigNode::LoadFile(path)); }

Criteria ParseCriteria(const std::string& text, const std::string& source) {
  return Parse(ConfigNode::LoadString(text, source));
}

std::vector<CriterionResult> EvaluateCriteria(const Criteria& criteria, const Store& store) {
  std::vector<CriterionResult> results;
  for (const Criterion& c : criteria.items) {
    CriterionResult r;
    r.criterion = c;
    if (c.kind == Criterion::Kind::kProbability) {
      if (store.trials() == 0) {
        throw InputError(store.path, 0, "/trials",
                         fmt::format("expected at least one trial for criterion '{}' ({}:{})",
                                     c.name, criteria.source, c.line));
      }
      const ConstraintResult k = EvaluateConstraint(store, c.constraint, c.confidence, 0.5);
      r.measured = ClopperPearsonLower(k.held, k.trials, c.confidence);
      r.passed = r.measured >= c.probability_at_least;
      r.bound = fmt::format(">= {} (one-sided Clopper-Pearson lower bound at {} % confidence)",
                            G(c.probability_at_least), G(100.0 * c.confidence));
      r.message =
          fmt::format("{} held in {} of {} trials (P = {}); one-sided {} % lower bound {} {} {}",
                      c.constraint, k.held, k.trials, G(k.probability), G(100.0 * c.confidence),
                      G(r.measured), r.passed ? ">=" : "<", G(c.probability_at_least));
    } else {
      const std::vector<double>* values = nullptr;
      const std::string cycles_prefix = "cycles/";
      if (c.metric.rfind(cycles_prefix, 0) == 0) {
        if (store.cycles) {
          if (const NumericColumn* col =
                  store.cycles->Find(c.metric.substr(cycles_prefix.size()))) {
            values = &col->values;
          }
        }
      } else if (const NumericColumn* col = store.Find(c.metric)) {
        values = &col->values;
      }
      if (values == nullptr) {
        throw InputError(criteria.source, c.line, "metric",
                         fmt::format("expected a numeric column that the store {} has ('{}' is "
                                     "not a /trials column, inputs/<name> or cycles/<name> of it)",
                                     store.path, c.metric));
      }
      std::size_t count = 0;
      r.measured = Statistic(c.statistic, *values, count);
      // A statistic over no values demonstrates nothing: it fails.
      r.passed = count > 0 && !std::isnan(r.measured) && (!c.at_most || r.measured <= *c.at_most) &&
                 (!c.at_least || r.measured >= *c.at_least);
      if (c.at_most && c.at_least) {
        r.bound = fmt::format("in [{}, {}]", G(*c.at_least), G(*c.at_most));
      } else if (c.at_most) {
        r.bound = fmt::format("<= {}", G(*c.at_most));
      } else {
        r.bound = fmt::format(">= {}", G(*c.at_least));
      }
      r.message = count == 0 ? fmt::format(
                                   "{} of {} over no values (the store has no value of it); "
                                   "expected {}: does not hold",
                                   c.statistic, c.metric, r.bound)
                             : fmt::format("{} of {} over {} values is {}; expected {}: {}",
                                           c.statistic, c.metric, count, G(r.measured), r.bound,
                                           r.passed ? "holds" : "does not hold");
    }
    results.push_back(std::move(r));
  }
  return results;
}

std::string XmlEscape(const std::string& text) {
  // XML 1.0 forbids most control characters; keep tab, CR and LF. The
  // entities are those of HTML, which XML reads alike.
  std::string allowed = text;
  for (char& c : allowed) {
    if (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n' && c != '\r') c = ' ';
  }
  return HtmlEscape(allowed);
}

void WriteJunit(std::ostream& out, const Criteria& criteria, const Store& store,
                const std::vector<CriterionResult>& results, double time_s) {
  const std::size_t failures = static_cast<std::size_t>(std::count_if(
      results.begin(), results.end(), [](const CriterionResult& r) { return !r.passed; }));
  const std::string suite = std::filesystem::path(criteria.source).stem().string();
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%S", &utc);
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out << fmt::format(
      "<testsuites name=\"corridor check\" tests=\"{}\" failures=\"{}\" errors=\"0\" "
      "time=\"{:.3f}\">\n",
      results.size(), failures, time_s);
  out << fmt::format(
      "  <testsuite name=\"{}\" tests=\"{}\" failures=\"{}\" errors=\"0\" skipped=\"0\" "
      "time=\"{:.3f}\" timestamp=\"{}\">\n",
      XmlEscape(suite), results.size(), failures, time_s, stamp);
  out << "    <properties>\n"
      << "      <property name=\"store\" value=\"" << XmlEscape(store.path) << "\"/>\n"
      << "      <property name=\"criteria\" value=\"" << XmlEscape(criteria.source) << "\"/>\n"
      << "      <property name=\"trials\" value=\"" << store.trials() << "\"/>\n"
      << "      <property name=\"failed_trials\" value=\"" << store.Failed() << "\"/>\n"
      << "    </properties>\n";
  for (const CriterionResult& r : results) {
    const std::string what = r.criterion.kind == Criterion::Kind::kProbability
                                 ? "constraint " + r.criterion.constraint
                                 : r.criterion.statistic + " of " + r.criterion.metric;
    out << "    <testcase name=\"" << XmlEscape(r.criterion.name)
        << "\" classname=\"corridor.check." << XmlEscape(suite) << "\" time=\"0\">\n";
    out << "      <properties>\n"
        << "        <property name=\"measured\" value=\"" << G(r.measured) << "\"/>\n"
        << "        <property name=\"bound\" value=\"" << XmlEscape(r.bound) << "\"/>\n"
        << "        <property name=\"line\" value=\"" << r.criterion.line << "\"/>\n"
        << "      </properties>\n";
    if (!r.passed) {
      out << "      <failure type=\"criterion\" message=\""
          << XmlEscape(fmt::format("{}: measured {}, expected {}", what, G(r.measured), r.bound))
          << "\">" << XmlEscape(r.message) << "</failure>\n";
    }
    out << "      <system-out>"
        << XmlEscape(fmt::format("measured {}; bound {}; {}", G(r.measured), r.bound, r.message))
        << "</system-out>\n";
    out << "    </testcase>\n";
  }
  out << "  </testsuite>\n</testsuites>\n";
}

}  // namespace corridor::reports
