#include "reports/html.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace corridor::reports {
namespace {

// A number for a table cell: 6 significant digits, an en dash for NaN.
std::string N(double v) {
  if (std::isnan(v)) return "&ndash;";
  if (std::isinf(v)) return v > 0 ? "&infin;" : "&minus;&infin;";
  return fmt::format("{:.6g}", v);
}

std::string Percent(double p) {
  if (std::isnan(p)) return "&ndash;";
  return fmt::format("{:.4f} %", 100.0 * p);
}

constexpr const char* kStyle = R"(
body { font-family: Helvetica, Arial, sans-serif; margin: 2em auto; max-width: 1100px;
       color: #222; line-height: 1.4; padding: 0 1em; }
h1 { font-size: 1.6em; margin-bottom: 0.2em; }
h2 { font-size: 1.25em; border-bottom: 2px solid #1f4e8c; padding-bottom: 0.2em;
     margin-top: 2em; }
table { border-collapse: collapse; margin: 0.8em 0; font-size: 0.9em; }
th, td { border: 1px solid #ccc; padding: 0.25em 0.55em; text-align: right; }
td:not(.l) { white-space: nowrap; }
th { background: #eef3fa; }
td.l, th.l { text-align: left; }
.ok { color: #1e7b34; font-weight: bold; }
.bad { color: #b0261b; font-weight: bold; }
.meta td { text-align: left; }
.note { color: #666; font-size: 0.9em; }
figure { margin: 1.2em 0; }
figure svg { width: 100%; height: auto; display: block; }
figcaption { font-size: 0.9em; color: #444; }
code { background: #f3f3f3; padding: 0 0.25em; }
.scroll { overflow-x: auto; }
td.unsupported { color: #999; font-style: italic; }
td.wrap { white-space: normal; text-align: left; max-width: 28em; }
@media print { body { max-width: none; margin: 0; } h2 { break-before: auto; }
               figure, table { break-inside: avoid; } .scroll { overflow: visible; } }
)";

// Background colour of a correlation cell: blue for negative, red for
// positive, stronger for larger |rho|.
std::string RhoColour(double rho) {
  if (std::isnan(rho)) return "#ffffff";
  const double a = std::min(1.0, std::abs(rho));
  const int fade = static_cast<int>(255.0 - 150.0 * a);
  return rho < 0 ? fmt::format("#{:02x}{:02x}ff", fade, fade)
                 : fmt::format("#ff{:02x}{:02x}", fade, fade);
}

void MetricRows(std::ostringstream& o, const std::vector<MetricSummary>& metrics, bool skip_ids) {
  o << "<div class=\"scroll\"><table><tr><th class=\"l\">metric</th><th class=\"l\">units</th>"
       "<th>count</th><th>mean</th><th>std</th><th>min</th>";
  if (!metrics.empty()) {
    for (const Percentile& p : metrics.front().summary.percentiles) {
      o << "<th>p" << fmt::format("{}", p.percent) << "</th>";
    }
  }
  o << "<th>max</th></tr>\n";
  for (const MetricSummary& m : metrics) {
    if (skip_ids && (m.name == "trial_index" || m.name == "status")) continue;
    o << "<tr><td class=\"l\"><code>" << HtmlEscape(m.name) << "</code></td><td class=\"l\">"
      << HtmlEscape(m.units) << "</td><td>" << m.summary.count << "</td><td>" << N(m.summary.mean)
      << "</td><td>" << N(m.summary.std) << "</td><td>" << N(m.summary.min) << "</td>";
    for (const Percentile& p : m.summary.percentiles) {
      if (PercentileSupported(p.percent, m.summary.count)) {
        o << "<td>" << N(p.value) << "</td>";
      } else {
        // The sample's extreme value, not an estimate of this percentile.
        o << "<td class=\"unsupported\" title=\"not supported by " << m.summary.count
          << " values: this is the sample's extreme\">" << N(p.value) << "&dagger;</td>";
      }
    }
    o << "<td>" << N(m.summary.max) << "</td></tr>\n";
  }
  o << "</table></div>\n<p class=\"note\">&dagger; A percentile the sample cannot support: "
       "with n values, the p-th percentile lies between two order statistics only when n p / 100 "
       "&ge; 1 and n (1 &minus; p / 100) &ge; 1; otherwise the entry is the smallest or largest "
       "value seen (for example the 99.865th percentile of fewer than 741 values).</p>\n";
}

// The width of an SVG's viewBox ("0 0 W H"), 0 when it has none.
int SvgWidth(const std::string& svg) {
  const std::string key = "viewBox=\"0 0 ";
  const std::size_t at = svg.find(key);
  if (at == std::string::npos) return 0;
  return std::atoi(svg.c_str() + at + key.size());
}

void Figure(std::ostringstream& o, const Plot& p) {
  const int width = SvgWidth(p.svg);
  o << "<figure id=\"plot-" << HtmlEscape(p.id) << "\" class=\"plot\""
    << (width > 0 ? fmt::format(" style=\"max-width:{}px\"", width) : std::string()) << ">\n"
    << p.svg << "\n<figcaption><b>" << HtmlEscape(p.title) << ".</b> " << HtmlEscape(p.caption)
    << "</figcaption></figure>\n";
}

}  // namespace

std::string HtmlEscape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string RenderHtml(const Report& r, const PlotSet& plots) {
  std::ostringstream o;
  const double c = r.options.confidence;
  o << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
    << "<title>Corridor campaign report: " << HtmlEscape(r.store_path) << "</title>\n"
    << "<style>" << kStyle << "</style>\n</head>\n<body>\n";
  o << "<h1>Corridor campaign report</h1>\n";
  o << "<table class=\"meta\">"
    << "<tr><th class=\"l\">store</th><td><code>" << HtmlEscape(r.store_path) << "</code></td></tr>"
    << "<tr><th class=\"l\">written by</th><td>corridor " << HtmlEscape(r.corridor_version)
    << " at " << HtmlEscape(r.created_utc) << "</td></tr>"
    << "<tr><th class=\"l\">guidance</th><td>"
    << HtmlEscape(r.guidance.empty() ? "(not recorded)" : r.guidance) << "</td></tr>"
    << "<tr><th class=\"l\">seed</th><td>" << r.seed << "</td></tr>"
    << "<tr><th class=\"l\">trials</th><td>" << r.trials << " stored of " << r.trials_planned
    << " planned"
    << (r.complete ? (*r.complete ? " (complete)" : " (<span class=\"bad\">incomplete</span>)")
                   : "")
    << "; " << r.failed << " failed</td></tr>"
    << "<tr><th class=\"l\">confidence</th><td>" << N(c) << " (target probability "
    << N(r.options.target_probability) << ")</td></tr></table>\n";

  if (!r.dispersions.empty()) {
    o << "<h2 id=\"dispersions\">Dispersions as configured</h2>\n<p>The campaign's "
         "<code>dispersions:</code> block as written (dispersions/README.md): each parameter's "
         "distribution, its parameters in the block's units, and the unit (<i>percent</i>: the "
         "spread is relative to the nominal value).</p>\n<table><tr><th class=\"l\">parameter</th>"
         "<th class=\"l\">distribution</th><th class=\"l\">parameters (bounds, sd, ...)</th>"
         "<th class=\"l\">unit</th></tr>\n";
    for (const DispersionRow& d : r.dispersions) {
      o << "<tr><td class=\"l\"><code>" << HtmlEscape(d.parameter) << "</code></td><td class=\"l\">"
        << HtmlEscape(d.distribution) << "</td><td class=\"wrap\">" << HtmlEscape(d.parameters)
        << "</td><td class=\"l\">" << HtmlEscape(d.unit) << "</td></tr>\n";
    }
    o << "</table>\n";
  }

  // Key findings: one line per constraint with its strongest driver.
  o << "<h2 id=\"summary\">Summary</h2>\n<ul>\n";
  const std::size_t inputs = r.inputs.size();
  for (std::size_t k = 0; k < r.constraints.size(); ++k) {
    const ConstraintResult& c_k = r.constraints[k];
    o << "<li><b>" << HtmlEscape(c_k.name) << "</b>: held in " << c_k.held << " of " << c_k.trials
      << " trials (" << Percent(c_k.probability) << ", " << N(100.0 * c) << " % interval "
      << Percent(c_k.interval.lower) << " &ndash; " << Percent(c_k.interval.upper) << "); "
      << (c_k.demonstrated
              ? "<span class=\"ok\">target demonstrated</span>"
              : fmt::format("<span class=\"bad\">target not demonstrated</span> ({} more "
                            "trials needed if all hold)",
                            c_k.additional_trials));
    // The input with the largest significant |rho| against this margin.
    if (k < 3 && inputs > 0) {
      const Correlation* best = nullptr;
      for (std::size_t i = 0; i < inputs; ++i) {
        const Correlation& x = r.correlations[k * inputs + i];
        if (!(x.value.p_value < 0.05)) continue;
        if (best == nullptr || std::abs(x.value.rho) > std::abs(best->value.rho)) best = &x;
      }
      if (best != nullptr) {
        o << "; strongest driver <code>" << HtmlEscape(best->input) << "</code> (Spearman "
          << N(best->value.rho) << ")";
      }
    }
    o << ".</li>\n";
  }
  o << "<li><b>failures</b>: " << r.failed << " of " << r.trials << " trials"
    << (r.failures.empty()
            ? ""
            : fmt::format(", most often &ldquo;{}&rdquo; ({})",
                          HtmlEscape(r.failures.front().reason), r.failures.front().count))
    << ".</li>\n";
  if (const MetricSummary* miss = r.Metric("miss_distance_m")) {
    const double p =
        miss->summary.percentiles.empty() ? std::nan("") : miss->summary.percentiles.back().value;
    o << "<li><b>miss distance</b>: median "
      << N(miss->summary.percentiles.size() > 2 ? miss->summary.percentiles[2].value : std::nan(""))
      << " m, p99.865 " << N(p) << " m, max " << N(miss->summary.max) << " m.</li>\n";
  }
  o << "</ul>\n";

  // Constraint satisfaction.
  o << "<h2 id=\"constraints\">Constraint satisfaction</h2>\n";
  o << "<p>A constraint held in a trial when its margin (1 &minus; peak / limit) is &ge; 0 and the "
       "trial did not fail; <i>all</i> holds when the three hold. The interval is the exact "
       "two-sided Clopper-Pearson interval at "
    << N(100.0 * c)
    << " % confidence. <i>Demonstrated</i> compares the one-sided Clopper-Pearson lower bound at "
       "the same confidence with the target probability "
    << N(r.options.target_probability)
    << "; the trials needed assume every further trial holds.</p>\n";
  o << "<table><tr><th class=\"l\">constraint</th><th>limit</th><th>held</th><th>trials</th>"
       "<th>P(held)</th><th>lower</th><th>upper</th><th>one-sided lower</th>"
       "<th>demonstrated</th><th>trials needed (0 failures)</th><th>trials needed "
       "(observed failures)</th><th>more trials</th></tr>\n";
  for (const ConstraintResult& k : r.constraints) {
    o << "<tr><td class=\"l\">" << HtmlEscape(k.name) << "</td><td>" << N(k.limit) << "</td><td>"
      << k.held << "</td><td>" << k.trials << "</td><td>" << Percent(k.probability) << "</td><td>"
      << Percent(k.interval.lower) << "</td><td>" << Percent(k.interval.upper) << "</td><td>"
      << Percent(k.lower_one_sided) << "</td><td class=\"" << (k.demonstrated ? "ok" : "bad")
      << "\">" << (k.demonstrated ? "yes" : "no") << "</td><td>" << k.trials_needed_no_failures
      << "</td><td>" << k.trials_needed << "</td><td>" << k.additional_trials << "</td></tr>\n";
  }
  o << "</table>\n";

  if (r.attainability) {
    const Attainability& a = *r.attainability;
    o << "<h3 id=\"attainability\">What full lift up could do</h3>\n<p>Each trial's environment "
         "and entry state flown at bank 0 throughout: an indicator of what any guidance could "
         "do there. A negative lift-up margin means the limit or the target was practically out "
         "of reach, whatever the guidance (counts over the "
      << a.trials << " trials that did not fail).</p>\n";
    o << "<table><tr><th class=\"l\"></th><th>trials</th><th>of which out of reach at full "
         "lift up</th></tr>\n";
    o << "<tr><td class=\"l\">all trials: heat-rate limit</td><td>" << a.trials << "</td><td>"
      << a.heat_rate_out_of_reach << "</td></tr>\n";
    o << "<tr><td class=\"l\">all trials: target range</td><td>" << a.trials << "</td><td>"
      << a.target_out_of_reach << "</td></tr>\n";
    o << "<tr><td class=\"l\">heat rate not held</td><td>" << a.heat_rate_not_held << "</td><td>"
      << a.heat_rate_not_held_out_of_reach << "</td></tr>\n";
    o << "<tr><td class=\"l\">missed by more than " << N(a.miss_threshold_m / 1e3) << " km</td><td>"
      << a.missed << "</td><td>" << a.missed_out_of_reach << "</td></tr>\n";
    o << "</table>\n";
  }

  auto plot = [&](const std::string& id) {
    for (const Plot& p : plots.plots) {
      if (p.id == id) Figure(o, p);
    }
  };
  o << "<h2 id=\"margins\">Margins</h2>\n";
  for (const char* k : kConstraintNames) plot(std::string("margin_") + k);

  o << "<h2 id=\"corridor\">Entry corridor</h2>\n";
  plot("altitude_speed");
  plot("altitude_time");
  plot("ground_track");

  o << "<h2 id=\"histories\">Path-constraint envelopes</h2>\n";
  for (const char* k : kConstraintNames) plot(std::string("history_") + k);

  o << "<h2 id=\"footprint\">Terminal footprint and miss distance</h2>\n";
  plot("footprint");
  if (r.footprint) {
    const Footprint& f = *r.footprint;
    o << "<table><tr><th class=\"l\">containment about the target</th><th>radius (km)</th>"
         "<th class=\"l\">supported by the sample</th></tr>\n";
    for (const ContainmentRadius& cr : f.containment) {
      o << "<tr><td class=\"l\">"
        << (cr.probability == 0.5 ? std::string("CEP (50 %)")
                                  : fmt::format("{:g} %", 100.0 * cr.probability))
        << "</td><td>" << fmt::format("{:.4g}", cr.radius) << "</td><td class=\"l\">"
        << (cr.supported ? "yes" : "no: the largest distance seen") << "</td></tr>\n";
    }
    o << "</table>\n<p>Normality of the footprint (Mardia, " << f.normality.count
      << " points): skewness statistic " << N(f.normality.skewness_statistic)
      << " (p = " << N(f.normality.skewness_p_value) << "), kurtosis z "
      << N(f.normality.kurtosis_z) << " (p = " << N(f.normality.kurtosis_p_value) << "): "
      << (f.normality.normal ? "normality not rejected at 5 %; the normal ellipse is drawn."
                             : "normality rejected at 5 % (or untestable); the empirical contour "
                               "is drawn instead of a normal ellipse.")
      << "</p>\n";
  }
  plot("miss_distance");

  o << "<h2 id=\"convergence\">Convergence with the trial count</h2>\n";
  plot("convergence_probability");
  plot("convergence_percentiles");

  // Failures.
  o << "<h2 id=\"failures\">Failures by reason</h2>\n";
  if (r.failures.empty()) {
    o << "<p class=\"ok\">No trial failed.</p>\n";
  } else {
    o << "<table><tr><th>status</th><th class=\"l\">reason</th><th>trials</th>"
         "<th class=\"l\">trial indices</th></tr>\n";
    for (const FailureGroup& g : r.failures) {
      std::string list;
      for (std::size_t i = 0; i < g.trials.size() && i < 20; ++i) {
        list += (i ? ", " : "") + std::to_string(g.trials[i]);
      }
      if (g.trials.size() > 20) list += fmt::format(", ... ({} more)", g.trials.size() - 20);
      o << "<tr><td>" << g.status << "</td><td class=\"l\">" << HtmlEscape(g.reason) << "</td><td>"
        << g.count << "</td><td class=\"l\">" << list << "</td></tr>\n";
    }
    o << "</table>\n";
  }

  // Worst trials.
  o << "<h2 id=\"worst\">Worst trials</h2>\n<p>The lowest margins, with the command that "
       "reproduces each trial.</p>\n";
  for (const WorstTrials& w : r.worst) {
    o << "<h3><code>" << HtmlEscape(w.margin)
      << "</code></h3>\n<table><tr><th>trial</th>"
         "<th>margin</th><th>status</th><th class=\"l\">reproduce</th></tr>\n";
    for (const WorstTrial& t : w.trials) {
      o << "<tr><td>" << t.trial_index << "</td><td class=\"" << (t.margin < 0 ? "bad" : "")
        << "\">" << N(t.margin) << "</td><td>" << t.status << "</td><td class=\"l\"><code>"
        << HtmlEscape(t.rerun_command) << "</code></td></tr>\n";
    }
    o << "</table>\n";
  }

  if (!r.worst_miss.trials.empty()) {
    o << "<h3><code>miss_distance_m</code> (largest first)</h3>\n<table><tr><th>trial</th>"
         "<th>miss distance (km)</th><th>status</th><th class=\"l\">reproduce</th></tr>\n";
    for (const WorstTrial& t : r.worst_miss.trials) {
      o << "<tr><td>" << t.trial_index << "</td><td>" << fmt::format("{:.4g}", t.margin / 1e3)
        << "</td><td>" << t.status << "</td><td class=\"l\"><code>" << HtmlEscape(t.rerun_command)
        << "</code></td></tr>\n";
    }
    o << "</table>\n";
  }

  // Sensitivity: regression and filtering.
  if (!r.sensitivity.empty()) {
    o << "<h2 id=\"sensitivity\">What to tighten: sensitivity</h2>\n<p>Standardized regression "
         "coefficients of each output on the sampled inputs (SRC: linear least squares on "
         "standardized values; SRRC: the same on ranks). |coefficient| near 1 means the input "
         "alone moves the output by about one standard deviation per standard deviation; R^2 "
         "says how much of the output's variance the fit explains (when R^2 is low the "
         "coefficients do not tell the story, look at the scatter plots).</p>\n";
    o << "<div class=\"scroll\"><table><tr><th class=\"l\">input</th>";
    for (const Sensitivity& sv : r.sensitivity) {
      o << "<th><code>" << HtmlEscape(sv.output) << "</code><br>SRC / SRRC</th>";
    }
    o << "</tr>\n";
    for (std::size_t i = 0; i < inputs; ++i) {
      o << "<tr><td class=\"l\"><code>" << HtmlEscape(r.inputs[i].name) << "</code></td>";
      for (const Sensitivity& sv : r.sensitivity) {
        o << "<td style=\"background:" << RhoColour(sv.rank.coefficients[i]) << "\">"
          << fmt::format("{:.3f}", sv.linear.coefficients[i]) << " / "
          << fmt::format("{:.3f}", sv.rank.coefficients[i]) << "</td>";
      }
      o << "</tr>\n";
    }
    o << "<tr><th class=\"l\">R^2 (trials)</th>";
    for (const Sensitivity& sv : r.sensitivity) {
      o << "<th>" << fmt::format("{:.3f} / {:.3f}", sv.linear.r_squared, sv.rank.r_squared) << " ("
        << sv.linear.count << ")</th>";
    }
    o << "</tr></table></div>\n";
    for (const Sensitivity& sv : r.sensitivity) plot("scatter_" + sv.output);
  }
  o << "<h3 id=\"sobol\">Variance-based (Sobol') indices</h3>\n";
  if (!r.sobol) {
    o << "<p class=\"note\">" << HtmlEscape(r.sobol_note) << "</p>\n";
  } else {
    const SobolAnalysis& a = *r.sobol;
    o << "<p>First-order index S<sub>i</sub> (Saltelli 2010): the share of the output's "
         "variance input i explains alone; total index S<sub>Ti</sub> (Jansen): the share that "
         "involves input i alone or with others. S<sub>Ti</sub> near 0: the input can be fixed "
         "anywhere in its range; S<sub>Ti</sub> - S<sub>i</sub>: its interactions. Brackets: "
         "bootstrap percentile intervals at "
      << fmt::format("{:g}", 100.0 * r.options.confidence)
      << " % over the design rows. Saltelli design of " << a.base_samples << " planned rows, "
      << a.groups << " rows with stored trials; a row is used only whole: " << a.groups_incomplete
      << " incomplete and " << a.groups_failed
      << " with a failed trial were dropped. Navigation errors and the density-profile process "
         "(when configured) are drawn per trial outside the design: their variance counts in "
         "V and raises every S<sub>Ti</sub>.</p>\n";
    o << "<div class=\"scroll\"><table><tr><th class=\"l\">input</th>";
    for (const SobolOutput& so : a.outputs) {
      o << "<th><code>" << HtmlEscape(so.output) << "</code><br>S<sub>i</sub> [CI]</th><th><code>"
        << HtmlEscape(so.output) << "</code><br>S<sub>Ti</sub> [CI]</th>";
    }
    o << "</tr>\n";
    const auto cell = [](const SobolIndex& x) {
      return fmt::format("{:.3f} <span class=\"note\">[{:.3f}, {:.3f}]</span>", x.estimate, x.lower,
                         x.upper);
    };
    for (std::size_t i = 0; i < a.inputs.size(); ++i) {
      o << "<tr><td class=\"l\"><code>" << HtmlEscape(a.inputs[i]) << "</code></td>";
      for (const SobolOutput& so : a.outputs) {
        o << "<td>" << cell(so.indices.first_order[i]) << "</td><td>" << cell(so.indices.total[i])
          << "</td>";
      }
      o << "</tr>\n";
    }
    o << "<tr><th class=\"l\">rows used</th>";
    for (const SobolOutput& so : a.outputs) {
      o << "<th colspan=\"2\">" << so.groups_used << "</th>";
    }
    o << "</tr></table></div>\n";
    plot("sobol_indices");
  }
  if (!r.filtering.empty()) {
    o << "<h3 id=\"filtering\">Monte Carlo filtering</h3>\n<p>For each limit (and for a miss "
         "of more than 10 km), the input values of the trials that held are compared with those "
         "of the trials that broke: Kolmogorov-Smirnov distance D (0: the same distribution, 1: "
         "disjoint) and its two-sided p-value (exact for up to 10000 values per group). A small "
         "p-value with a large D marks an input whose range decides the outcome; the median "
         "shift says in which direction (broke minus held). Empty cells: every trial held or "
         "every trial broke.</p>\n<div class=\"scroll\"><table><tr><th class=\"l\">input</th>";
    std::vector<std::string> outcomes;
    for (const Filtering& f : r.filtering) {
      if (std::find(outcomes.begin(), outcomes.end(), f.outcome) == outcomes.end()) {
        outcomes.push_back(f.outcome);
      }
    }
    for (const std::string& oc : outcomes) {
      o << "<th>" << HtmlEscape(oc == "miss" ? "miss > 10 km" : oc) << "<br>D (p) shift</th>";
    }
    o << "</tr>\n";
    for (std::size_t i = 0; i < inputs; ++i) {
      o << "<tr><td class=\"l\"><code>" << HtmlEscape(r.inputs[i].name) << "</code></td>";
      for (std::size_t k = 0; k < outcomes.size(); ++k) {
        const Filtering& f = r.filtering[k * inputs + i];
        if (std::isnan(f.result.ks.statistic)) {
          o << "<td>&ndash;</td>";
          continue;
        }
        const bool strong = f.result.ks.p_value < 0.01;
        o << "<td" << (strong ? " class=\"bad\"" : "") << ">"
          << fmt::format("{:.3f}", f.result.ks.statistic) << " <span class=\"note\">("
          << fmt::format("{:.2g}", f.result.ks.p_value) << ")</span> "
          << fmt::format("{:+.3g}", f.result.ks.shift) << "</td>";
      }
      o << "</tr>\n";
    }
    o << "<tr><th class=\"l\">trials held / broke</th>";
    for (std::size_t k = 0; k < outcomes.size(); ++k) {
      const Filtering& f = r.filtering[k * inputs];
      o << "<th>" << f.result.held << " / " << f.result.broke << "</th>";
    }
    o << "</tr></table></div>\n";
  }

  // Drivers.
  o << "<h2 id=\"drivers\">What drives the margins</h2>\n";
  if (r.correlations.empty()) {
    o << "<p class=\"note\">The store records no sampled inputs.</p>\n";
  } else {
    o << "<p>Spearman rank correlation of each margin with each sampled input (two-sided "
         "p-value in brackets). A strongly negative value means larger values of the input "
         "erode the margin.</p>\n<div class=\"scroll\"><table><tr><th class=\"l\">input</th>";
    for (const char* k : kConstraintNames) {
      o << "<th><code>margin_" << k << "</code></th>";
    }
    o << "</tr>\n";
    for (std::size_t i = 0; i < inputs; ++i) {
      o << "<tr><td class=\"l\"><code>" << HtmlEscape(r.inputs[i].name) << "</code></td>";
      for (std::size_t k = 0; k < 3; ++k) {
        const Correlation& x = r.correlations[k * inputs + i];
        o << "<td style=\"background:" << RhoColour(x.value.rho) << "\">" << N(x.value.rho)
          << " <span class=\"note\">(" << N(x.value.p_value) << ")</span></td>";
      }
      o << "</tr>\n";
    }
    o << "</table></div>\n";
  }

  o << "<h2 id=\"solver\">Solver times</h2>\n";
  plot("solver_cycles");
  plot("solver_trials");
  if (!r.cycles.empty()) {
    o << "<h3>Guidance cycles (<code>/cycles</code>)</h3>\n";
    MetricRows(o, r.cycles, true);
  }

  o << "<h2 id=\"metrics\">All metrics</h2>\n<p>Every numeric <code>/trials</code> column; "
       "NaN values (quantities a failed trial could not measure) are left out. Percentiles "
       "interpolate linearly between order statistics.</p>\n";
  MetricRows(o, r.metrics, true);
  if (!r.inputs.empty()) {
    o << "<h3>Sampled inputs (<code>/trials/inputs</code>)</h3>\n";
    MetricRows(o, r.inputs, false);
  }

  if (!plots.notes.empty()) {
    o << "<h2 id=\"notes\">Notes</h2>\n<ul>\n";
    for (const std::string& n : plots.notes)
      o << "<li class=\"note\">" << HtmlEscape(n) << "</li>\n";
    o << "</ul>\n";
  }
  o << "<p class=\"note\">Numbers on this page are in <code>report.json</code> beside it; the "
       "trial "
       "table is <code>trials.csv</code>.</p>\n</body>\n</html>\n";
  return o.str();
}

}  // namespace corridor::reports
