#include "reports/plots.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <sstream>

extern char** environ;

namespace corridor::reports {
namespace {

namespace fs = std::filesystem;

// Most points drawn in one scatter or CDF curve; larger samples are thinned
// evenly so that the page stays small (statistics always use every value).
constexpr std::size_t kMaxDrawnPoints = 4000;

// A private temporary directory, removed with everything in it on
// destruction.
class TempDir {
 public:
  TempDir() {
    const char* base = std::getenv("TMPDIR");
    std::string pattern = std::string(base && *base ? base : "/tmp") + "/corridor-plots-XXXXXX";
    std::vector<char> buffer(pattern.begin(), pattern.end());
    buffer.push_back('\0');
    if (::mkdtemp(buffer.data()) != nullptr) path_ = buffer.data();
  }
  ~TempDir() {
    if (path_.empty()) return;
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  bool ok() const { return !path_.empty(); }
  std::string file(const std::string& name) const { return path_ + "/" + name; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// A string literal for a gnuplot script (single quotes, '' for a quote).
std::string Q(const std::string& s) {
  std::string out = "'";
  for (const char c : s) {
    if (c == '\'') out += '\'';
    out += c;
  }
  return out + "'";
}

std::string G(double v) { return fmt::format("{:.10g}", v); }

std::string Header(const std::string& svg_path, int width, int height) {
  return fmt::format(
      "set encoding utf8\n"
      "set terminal svg size {},{} dynamic noenhanced font 'Helvetica,12' background rgb "
      "'white'\n"
      "set output {}\n"
      "set grid lc rgb '#dddddd'\n"
      "set key opaque box lc rgb '#bbbbbb'\n"
      "set border lc rgb '#444444'\n",
      width, height, Q(svg_path));
}

std::vector<double> Finite(const std::vector<double>& v) {
  std::vector<double> out;
  for (const double x : v) {
    if (std::isfinite(x)) out.push_back(x);
  }
  return out;
}

// Indices 0..n-1 thinned to at most kMaxDrawnPoints, keeping the first and
// last.
std::vector<std::size_t> Thin(std::size_t n) {
  std::vector<std::size_t> idx;
  if (n <= kMaxDrawnPoints) {
    for (std::size_t i = 0; i < n; ++i) idx.push_back(i);
    return idx;
  }
  for (std::size_t k = 0; k < kMaxDrawnPoints; ++k) {
    idx.push_back(k * (n - 1) / (kMaxDrawnPoints - 1));
  }
  return idx;
}

void WriteHistogramData(const std::string& path, const Histogram& h) {
  std::ofstream out(path);
  for (std::size_t i = 0; i < h.counts.size(); ++i) {
    out << G(0.5 * (h.edges[i] + h.edges[i + 1])) << ' ' << h.counts[i] << ' '
        << G(h.edges[i + 1] - h.edges[i]) << '\n';
  }
}

void WriteCdfData(const std::string& path, const EmpiricalCdf& cdf) {
  std::ofstream out(path);
  for (const std::size_t i : Thin(cdf.values.size())) {
    out << G(cdf.values[i]) << ' ' << G(cdf.probabilities[i]) << '\n';
  }
}

std::string ReadSvg(const std::string& path) {
  std::ifstream in(path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string s = buffer.str();
  const std::size_t start = s.find("<svg");
  if (start == std::string::npos) return {};
  return s.substr(start);
}

// Runs one plot's script and appends the plot (or a note) to `set`.
void Draw(const TempDir& dir, const std::string& id, const std::string& title,
          const std::string& caption, const std::string& script, PlotSet& set) {
  const std::string script_path = dir.file(id + ".gp");
  {
    std::ofstream out(script_path);
    out << script;
  }
  std::string error;
  if (!RunGnuplot(dir.path(), script_path, error)) {
    set.notes.push_back(fmt::format("{}: not drawn ({})", title, error));
    return;
  }
  std::string svg = ReadSvg(dir.file(id + ".svg"));
  if (svg.empty()) {
    set.notes.push_back(fmt::format("{}: not drawn (gnuplot wrote no SVG)", title));
    return;
  }
  set.plots.push_back({id, title, caption, std::move(svg)});
}

// Histogram (left) and CDF (right) of one metric, with vertical lines.
void DistributionPlot(const TempDir& dir, const std::string& id, const std::string& title,
                      const std::string& caption, const std::string& xlabel,
                      const std::vector<double>& values,
                      const std::vector<std::pair<double, std::string>>& lines, PlotSet& set) {
  const std::vector<double> finite = Finite(values);
  if (finite.empty()) {
    set.notes.push_back(fmt::format("{}: not drawn (no finite values)", title));
    return;
  }
  const std::size_t bins =
      std::clamp<std::size_t>(static_cast<std::size_t>(std::sqrt(finite.size())), 5, 50);
  WriteHistogramData(dir.file(id + "_hist.dat"), MakeHistogram(finite, bins));
  WriteCdfData(dir.file(id + "_cdf.dat"), MakeEmpiricalCdf(finite));
  std::string s = Header(dir.file(id + ".svg"), 960, 400);
  s += "set multiplot layout 1,2\nunset key\n";
  std::string arrows;
  for (const auto& [x, label] : lines) {
    arrows += fmt::format(
        "set arrow from {0}, graph 0 to {0}, graph 1 nohead lw 2 lc rgb '#c0392b' dt 2 front\n"
        "set label {1} at {0}, graph 0.95 left offset 0.5,0 tc rgb '#c0392b' front\n",
        G(x), Q(label));
  }
  // Keep the lines inside the picture when they lie outside the sample.
  double lo = *std::min_element(finite.begin(), finite.end());
  double hi = *std::max_element(finite.begin(), finite.end());
  for (const auto& line : lines) {
    lo = std::min(lo, line.first);
    hi = std::max(hi, line.first);
  }
  const double pad = hi > lo ? 0.04 * (hi - lo) : 0.5;
  const std::string xrange = fmt::format("set xrange [{}:{}]\n", G(lo - pad), G(hi + pad));
  s += xrange + arrows;
  s += fmt::format("set xlabel {}\nset ylabel 'trials'\nset title 'Histogram'\n", Q(xlabel));
  s += "set style fill solid 0.6 border lc rgb '#1f4e8c'\nset yrange [0:*]\n";
  s += fmt::format("plot {} using 1:2:3 with boxes lc rgb '#5b8fd1' notitle\n",
                   Q(dir.file(id + "_hist.dat")));
  s += "unset arrow\nunset label\n" + xrange + arrows;
  s += fmt::format("set ylabel 'fraction of trials <= x'\nset title 'Empirical CDF'\n");
  s += "set yrange [0:1.02]\n";
  s += fmt::format("plot {} using 1:2 with steps lw 2 lc rgb '#1f4e8c' notitle\n",
                   Q(dir.file(id + "_cdf.dat")));
  s += "unset multiplot\n";
  Draw(dir, id, title, caption, s, set);
}

// Rotates east/north km into downrange/crossrange km for a heading
// clockwise from north.
std::pair<double, double> DownCross(double east, double north, double heading_deg) {
  const double h = heading_deg * std::numbers::pi / 180.0;
  return {east * std::sin(h) + north * std::cos(h), east * std::cos(h) - north * std::sin(h)};
}

void FootprintPlot(const TempDir& dir, const Footprint& f, PlotSet& set) {
  {
    std::ofstream out(dir.file("footprint_points.dat"));
    for (const std::size_t i : Thin(f.count)) {
      out << G(f.crossrange_km[i]) << ' ' << G(f.downrange_km[i]) << '\n';
    }
  }
  const bool ellipse = std::isfinite(f.semi_major_km) && f.normality.normal;
  {
    std::ofstream out(dir.file("footprint_ellipse.dat"));
    const double a = f.orientation_deg * std::numbers::pi / 180.0;
    for (int k = 0; k <= 180; ++k) {
      const double t = 2.0 * std::numbers::pi * k / 180.0;
      const double u = f.semi_major_km * std::cos(t);
      const double v = f.semi_minor_km * std::sin(t);
      const auto [d, c] =
          DownCross(f.mean_east_km + u * std::cos(a) - v * std::sin(a),
                    f.mean_north_km + u * std::sin(a) + v * std::cos(a), f.heading_deg);
      out << G(c) << ' ' << G(d) << '\n';
    }
  }
  {
    std::ofstream out(dir.file("footprint_contour.dat"));
    for (std::size_t k = 0; k <= f.contour_km.size() && !f.contour_km.empty(); ++k) {
      const auto& q = f.contour_km[k % f.contour_km.size()];
      const auto [d, c] = DownCross(q.first, q.second, f.heading_deg);
      out << G(c) << ' ' << G(d) << '\n';
    }
  }
  {
    std::ofstream out(dir.file("footprint_circles.dat"));
    for (const ContainmentRadius& r : f.containment) {
      for (int k = 0; k <= 180; ++k) {
        const double t = 2.0 * std::numbers::pi * k / 180.0;
        out << G(r.radius * std::cos(t)) << ' ' << G(r.radius * std::sin(t)) << '\n';
      }
      out << "\n\n";
    }
  }
  std::string s = Header(dir.file("footprint.svg"), 980, 640);
  s += "set size ratio -1\nset xlabel 'crossrange, right of the target heading (km)'\n"
       "set ylabel 'downrange along the target heading (km)'\n"
       "set title 'Terminal footprint about the target'\nset key outside right top vertical\n";
  s += fmt::format("plot {} using 1:2 with points pt 7 ps 0.35 lc rgb '#5b8fd1' title 'trials'",
                   Q(dir.file("footprint_points.dat")));
  const char* colours[] = {"#1e7b34", "#d68910", "#7d3c98"};
  for (std::size_t i = 0; i < f.containment.size() && i < 3; ++i) {
    const ContainmentRadius& r = f.containment[i];
    s += fmt::format(
        ", {} index {} using 1:2 with lines lw 1.5 dt {} lc rgb '{}' title {}",
        Q(dir.file("footprint_circles.dat")), i, r.supported ? 1 : 3, colours[i],
        Q(fmt::format("{} {:.4g} km{}", i == 0 ? "CEP" : fmt::format("{:g} %", 100 * r.probability),
                      r.radius, r.supported ? "" : " (beyond the sample)")));
  }
  if (ellipse) {
    s += fmt::format(", {} using 1:2 with lines lw 2 lc rgb '#c0392b' title '{} % normal ellipse'",
                     Q(dir.file("footprint_ellipse.dat")), G(100.0 * f.probability));
  } else if (!f.contour_km.empty()) {
    s += fmt::format(
        ", {} using 1:2 with lines lw 2 lc rgb '#c0392b' title 'empirical {:g} % contour'",
        Q(dir.file("footprint_contour.dat")), 100.0 * f.contour_probability);
  }
  s += fmt::format(", '-' using 1:2 with points pt 3 ps 2.5 lw 2 lc rgb '#111111' title {}\n",
                   Q(f.has_target ? "target" : "mean point (no target in store)"));
  if (f.has_target) {
    s += "0 0\ne\n";
  } else {
    const auto [d, c] = DownCross(f.mean_east_km, f.mean_north_km, f.heading_deg);
    s += fmt::format("{} {}\ne\n", G(c), G(d));
  }
  std::string radii;
  for (const ContainmentRadius& r : f.containment) {
    radii += fmt::format(
        "{}{} {:.3g} km{}", radii.empty() ? "" : ", ",
        r.probability == 0.5 ? "CEP (50 %)" : fmt::format("{:g} %", 100 * r.probability), r.radius,
        r.supported ? "" : " (not supported by the sample: the largest distance)");
  }
  const std::string shape =
      ellipse
          ? fmt::format(
                "Mardia's test does not reject bivariate normality at 5 % (skewness p = {:.3g}, "
                "kurtosis p = {:.3g}), so the {} % ellipse of the normal distribution with the "
                "sample mean and covariance is drawn: semi-axes {:.3g} km and {:.3g} km.",
                f.normality.skewness_p_value, f.normality.kurtosis_p_value,
                G(100.0 * f.probability), f.semi_major_km, f.semi_minor_km)
          : fmt::format(
                "Mardia's test rejects bivariate normality at 5 % or cannot be applied "
                "(skewness p = {:.3g}, kurtosis p = {:.3g}), so no normal ellipse is drawn; the "
                "contour is the convex hull of the {:g} % of trials nearest the mean in "
                "Mahalanobis distance.",
                f.normality.skewness_p_value, f.normality.kurtosis_p_value,
                100.0 * f.contour_probability);
  const std::string caption = fmt::format(
      "Final positions of the {} trials that did not fail, downrange along the target heading "
      "({:.4g} deg from north) and crossrange to its right, in a local plane (R = {} km). "
      "Containment radii about the target from the trials: {}. {}",
      f.count, f.heading_deg, G(kFootprintRadiusKm), radii, shape);
  Draw(dir, "footprint", "Terminal footprint", caption, s, set);
}

void BandsPlot(const TempDir& dir, const std::string& id, const std::string& title,
               const std::string& caption, const std::string& xlabel, const std::string& ylabel,
               const Bands& b, double limit, double x_scale, PlotSet& set) {
  if (b.grid.empty()) {
    set.notes.push_back(fmt::format("{}: not drawn (no trajectory samples)", title));
    return;
  }
  {
    std::ofstream out(dir.file(id + ".dat"));
    for (std::size_t i = 0; i < b.grid.size(); ++i) {
      out << G(x_scale * b.grid[i]) << ' ' << G(b.p0[i]) << ' ' << G(b.p5[i]) << ' ' << G(b.p50[i])
          << ' ' << G(b.p95[i]) << ' ' << G(b.p100[i]) << '\n';
    }
  }
  std::string s = Header(dir.file(id + ".svg"), 960, 420);
  s += fmt::format("set xlabel {}\nset ylabel {}\nset title {}\n", Q(xlabel), Q(ylabel), Q(title));
  s += "set style fill solid 1.0 noborder\nset key outside right top vertical\n";
  // Keep the limit line inside the picture, above the bands.
  double top = 0.0;
  for (const double v : b.p100) top = std::max(top, v);
  if (std::isfinite(limit)) top = std::max(top, limit);
  if (top > 0.0) s += fmt::format("set yrange [*:{}]\n", G(1.08 * top));
  const std::string data = Q(dir.file(id + ".dat"));
  s += fmt::format(
      "plot {0} using 1:2:6 with filledcurves lc rgb '#d6e4f5' title 'min-max', "
      "{0} using 1:3:5 with filledcurves lc rgb '#9dbfe8' title '5-95 %', "
      "{0} using 1:4 with lines lw 2 lc rgb '#1f4e8c' title 'median'",
      data);
  if (std::isfinite(limit)) {
    s += fmt::format(", {} with lines lw 2 dt 2 lc rgb '#c0392b' title 'limit {}'", G(limit),
                     G(limit));
  }
  s += "\n";
  Draw(dir, id, title, caption, s, set);
}

void CdfCurves(const TempDir& dir, const std::string& id, const std::string& title,
               const std::string& caption, const std::string& xlabel,
               const std::vector<std::pair<std::string, std::vector<double>>>& series,
               PlotSet& set) {
  std::string plot;
  bool all_positive = true;
  std::size_t k = 0;
  for (const auto& [name, values] : series) {
    const std::vector<double> finite = Finite(values);
    // A series without one positive time (open-loop guidance solves nothing)
    // would draw an empty curve: leave it out and say so.
    if (std::none_of(finite.begin(), finite.end(), [](double v) { return v > 0.0; })) {
      set.notes.push_back(fmt::format("{}: {} left out (no positive value)", title, name));
      continue;
    }
    for (const double v : finite) all_positive = all_positive && v > 0.0;
    const std::string file = dir.file(fmt::format("{}_{}.dat", id, k++));
    WriteCdfData(file, MakeEmpiricalCdf(finite));
    const double p99 = Percentiles(finite, std::vector<double>{99.0}).front();
    plot += fmt::format("{}{} using 1:2 with steps lw 2 title {}", plot.empty() ? "" : ", ",
                        Q(file), Q(fmt::format("{} (p99 {:.4g} s)", name, p99)));
  }
  if (plot.empty()) {
    set.notes.push_back(fmt::format("{}: not drawn (no series with a positive value)", title));
    return;
  }
  std::string s = Header(dir.file(id + ".svg"), 960, 420);
  if (all_positive) s += "set logscale x 10\nset format x '%.0e'\n";
  s += fmt::format(
      "set xlabel {}\nset ylabel 'fraction <= x'\nset title {}\nset yrange [0:1.02]\n"
      "set key bottom right\n"
      "set arrow from graph 0, first 0.99 to graph 1, first 0.99 nohead dt 3 lc rgb '#888888'\n",
      Q(xlabel), Q(title));
  s += "plot " + plot + "\n";
  Draw(dir, id, title, caption, s, set);
}

// The stored trajectories a fan draws: at most `most`, evenly spread.
std::vector<const TrajectorySeries*> FanTrajectories(const Store& store, std::size_t most) {
  std::vector<const TrajectorySeries*> out;
  const std::size_t n = store.trajectories.size();
  if (n == 0) return out;
  const std::size_t k = std::min(n, most);
  for (std::size_t i = 0; i < k; ++i) {
    out.push_back(&store.trajectories[k == 1 ? 0 : i * (n - 1) / (k - 1)]);
  }
  return out;
}

// The stored trajectory of the trial with the lowest smallest margin (a
// failed trial counts as lowest), or nullptr.
const TrajectorySeries* WorstStored(const Store& store, double& worst_margin) {
  std::map<std::int64_t, std::size_t> row_of;
  for (std::size_t i = 0; i < store.trials(); ++i) row_of[store.trial_index[i]] = i;
  const TrajectorySeries* worst = nullptr;
  worst_margin = std::numeric_limits<double>::infinity();
  for (const TrajectorySeries& t : store.trajectories) {
    const auto it = row_of.find(t.trial_index);
    if (it == row_of.end()) continue;
    double m = store.status[it->second] != 0 ? -std::numeric_limits<double>::infinity()
                                             : std::numeric_limits<double>::infinity();
    for (const char* c : kConstraintNames) {
      const double v = store.Find(std::string("margin_") + c)->values[it->second];
      if (std::isfinite(v)) m = std::min(m, v);
    }
    if (worst == nullptr || m < worst_margin) {
      worst = &t;
      worst_margin = m;
    }
  }
  return worst;
}

// Writes x/y of trajectories as gnuplot blocks (blank line between curves).
void WriteCurves(const std::string& path, const std::vector<const TrajectorySeries*>& curves,
                 std::vector<double> TrajectorySeries::*x, double x_scale,
                 std::vector<double> TrajectorySeries::*y, double y_scale) {
  std::ofstream out(path);
  for (const TrajectorySeries* t : curves) {
    const std::vector<double>& xv = t->*x;
    const std::vector<double>& yv = t->*y;
    const std::size_t n = std::min(xv.size(), yv.size());
    const std::size_t step = std::max<std::size_t>(1, n / 400);
    for (std::size_t i = 0; i < n; i += step) {
      if (std::isfinite(xv[i]) && std::isfinite(yv[i])) {
        out << G(x_scale * xv[i]) << ' ' << G(y_scale * yv[i]) << '\n';
      }
    }
    out << "\n";
  }
}

// Altitude against speed (or time): bands, a fan of trials, the worst stored
// trial, the boundary curves and the target altitude.
void CorridorPlot(const TempDir& dir, const Store& store, bool against_speed,
                  const std::vector<CorridorBoundary>& boundaries, PlotSet& set) {
  const std::string id = against_speed ? "altitude_speed" : "altitude_time";
  const std::string title =
      against_speed ? "Entry corridor: altitude against speed" : "Altitude against time";
  // Bands of altitude over speed (first passage of each speed) or time.
  std::vector<std::vector<double>> negated;
  std::vector<const std::vector<double>*> xs;
  std::vector<const std::vector<double>*> ys;
  negated.reserve(store.trajectories.size());
  for (const TrajectorySeries& t : store.trajectories) {
    if (t.altitude_m.empty() || (against_speed && t.speed_m_s.empty())) continue;
    if (against_speed) {
      std::vector<double> n;
      for (const double v : t.speed_m_s) n.push_back(-v);
      negated.push_back(std::move(n));
      xs.push_back(&negated.back());
    } else {
      xs.push_back(&t.time_s);
    }
    ys.push_back(&t.altitude_m);
  }
  const Bands b = PercentileBands(xs, ys, 300);
  if (b.grid.empty()) {
    set.notes.push_back(fmt::format("{}: not drawn (no trajectory samples)", title));
    return;
  }
  const double xs_scale = against_speed ? -1e-3 : 1.0;
  {
    std::ofstream out(dir.file(id + ".dat"));
    for (std::size_t i = 0; i < b.grid.size(); ++i) {
      out << G(xs_scale * b.grid[i]) << ' ' << G(b.p0[i] / 1e3) << ' ' << G(b.p5[i] / 1e3) << ' '
          << G(b.p50[i] / 1e3) << ' ' << G(b.p95[i] / 1e3) << ' ' << G(b.p100[i] / 1e3) << '\n';
    }
  }
  auto x_member = against_speed ? &TrajectorySeries::speed_m_s : &TrajectorySeries::time_s;
  const double x_scale = against_speed ? 1e-3 : 1.0;
  const std::vector<const TrajectorySeries*> fan = FanTrajectories(store, 40);
  WriteCurves(dir.file(id + "_fan.dat"), fan, x_member, x_scale, &TrajectorySeries::altitude_m,
              1e-3);
  double worst_margin = 0.0;
  const TrajectorySeries* worst = WorstStored(store, worst_margin);
  if (worst != nullptr) {
    WriteCurves(dir.file(id + "_worst.dat"), {worst}, x_member, x_scale,
                &TrajectorySeries::altitude_m, 1e-3);
  }
  const bool nominal =
      store.nominal && !store.nominal->altitude_m.empty() && !((*store.nominal).*x_member).empty();
  if (nominal) {
    WriteCurves(dir.file(id + "_nominal.dat"), {&*store.nominal}, x_member, x_scale,
                &TrajectorySeries::altitude_m, 1e-3);
  }
  double top = 0.0;
  for (const double v : b.p100) top = std::max(top, v / 1e3);
  std::string s = Header(dir.file(id + ".svg"), 980, 560);
  s += fmt::format("set xlabel {}\nset ylabel 'altitude (km)'\nset title {}\n",
                   Q(against_speed ? "speed (km/s)" : "time (s)"), Q(title));
  // The corridor leaves the top left (slow and high) empty against speed,
  // and the top right (late and high) against time: the key goes there.
  s += fmt::format("set style fill solid 1.0 noborder\nset key inside {} top vertical opaque\n",
                   against_speed ? "left" : "right");
  s += fmt::format("set yrange [0:{}]\n", G(1.08 * top));
  if (against_speed) {
    double vmax = 0.0;
    for (const double v : b.grid) vmax = std::max(vmax, -v / 1e3);
    s += fmt::format("set xrange [0:{}]\n", G(1.04 * vmax));
  }
  const std::string data = Q(dir.file(id + ".dat"));
  s += fmt::format(
      "plot {0} using 1:2:6 with filledcurves lc rgb '#d6e4f5' title 'min-max', "
      "{0} using 1:3:5 with filledcurves lc rgb '#9dbfe8' title '5-95 %', "
      "{1} using 1:2 with lines lw 0.5 lc rgb '#7f8c8d' title '{2} trials', "
      "{0} using 1:4 with lines lw 2 lc rgb '#1f4e8c' title 'median'",
      data, Q(dir.file(id + "_fan.dat")), fan.size());
  if (worst != nullptr) {
    s += fmt::format(", {} using 1:2 with lines lw 2.5 lc rgb '#c0392b' title {}",
                     Q(dir.file(id + "_worst.dat")),
                     Q(fmt::format("worst stored trial {} (min margin {:.3g})", worst->trial_index,
                                   worst_margin)));
  }
  if (nominal) {
    s += fmt::format(
        ", {} using 1:2 with lines lw 2 dt 4 lc rgb '#000000' title {}",
        Q(dir.file(id + "_nominal.dat")),
        Q(store.nominal_source == "reference" ? "nominal reference (planned)" : "nominal flight"));
  }
  if (against_speed) {
    const char* colours[] = {"#e67e22", "#8e44ad", "#16a085"};
    for (std::size_t k = 0; k < boundaries.size(); ++k) {
      const std::string file = dir.file(fmt::format("{}_boundary_{}.dat", id, k));
      std::ofstream out(file);
      for (std::size_t i = 0; i < boundaries[k].speed_m_s.size(); ++i) {
        if (std::isfinite(boundaries[k].altitude_m[i])) {
          out << G(boundaries[k].speed_m_s[i] / 1e3) << ' ' << G(boundaries[k].altitude_m[i] / 1e3)
              << '\n';
        }
      }
      s += fmt::format(", {} using 1:2 with lines lw 2 dt 2 lc rgb '{}' title {}", Q(file),
                       colours[k % 3], Q(boundaries[k].name));
    }
  }
  if (std::isfinite(store.target_altitude_m)) {
    s += fmt::format(", {} with lines lw 1.5 dt 4 lc rgb '#111111' title {}",
                     G(store.target_altitude_m / 1e3),
                     Q(fmt::format("target altitude {:.4g} km", store.target_altitude_m / 1e3)));
  }
  s += "\n";
  const std::string caption = fmt::format(
      "Altitude percentile bands over {} stored trajectories{}, {} of them drawn as thin lines, "
      "and the stored trial with the smallest margin in red.{}{}",
      xs.size(),
      against_speed ? " against speed (each trajectory taken at the first time it slows to each "
                      "speed)"
                    : " against time (only trajectories still flying count)",
      fan.size(),
      against_speed && !boundaries.empty()
          ? " Dashed curves: the altitude at which heat rate, dynamic pressure and normal load "
            "reach their limits at each speed on the nominal mission models (flight below a "
            "curve breaks that limit; normal load taken at the angle-of-attack profile)."
          : "",
      std::isfinite(store.target_altitude_m) ? " The dotted line is the target altitude." : "");
  Draw(dir, id, title, caption, s, set);
}

void GroundTrackPlot(const TempDir& dir, const Store& store, PlotSet& set) {
  std::vector<const TrajectorySeries*> fan;
  for (const TrajectorySeries* t : FanTrajectories(store, 200)) {
    if (!t->longitude_deg.empty() && !t->latitude_deg.empty()) fan.push_back(t);
  }
  if (fan.empty()) {
    set.notes.push_back("Ground track: not drawn (the trajectories have no longitude/latitude)");
    return;
  }
  WriteCurves(dir.file("ground_track.dat"), fan, &TrajectorySeries::longitude_deg, 1.0,
              &TrajectorySeries::latitude_deg, 1.0);
  double worst_margin = 0.0;
  const TrajectorySeries* worst = WorstStored(store, worst_margin);
  std::string s = Header(dir.file("ground_track.svg"), 980, 520);
  s += "set xlabel 'longitude (deg)'\nset ylabel 'latitude (deg)'\n"
       "set title 'Ground tracks'\nset key outside right top vertical\n";
  s += fmt::format("plot {} using 1:2 with lines lw 0.6 lc rgb '#5b8fd1' title '{} trials'",
                   Q(dir.file("ground_track.dat")), fan.size());
  if (worst != nullptr && !worst->longitude_deg.empty()) {
    WriteCurves(dir.file("ground_track_worst.dat"), {worst}, &TrajectorySeries::longitude_deg, 1.0,
                &TrajectorySeries::latitude_deg, 1.0);
    s += fmt::format(", {} using 1:2 with lines lw 2.5 lc rgb '#c0392b' title {}",
                     Q(dir.file("ground_track_worst.dat")),
                     Q(fmt::format("worst stored trial {}", worst->trial_index)));
  }
  const bool target =
      std::isfinite(store.target_latitude_deg) && std::isfinite(store.target_longitude_deg);
  if (target) {
    s += ", '-' using 1:2 with points pt 3 ps 2.5 lw 2 lc rgb '#111111' title 'target'\n";
    s += fmt::format("{} {}\ne\n", G(store.target_longitude_deg), G(store.target_latitude_deg));
  } else {
    s += "\n";
  }
  Draw(dir, "ground_track", "Ground tracks",
       fmt::format("Longitude and latitude of {} stored trajectories (evenly chosen), the worst "
                   "stored trial in red, and the target.",
                   fan.size()),
       s, set);
}

void ConvergencePlots(const TempDir& dir, const Report& report, PlotSet& set) {
  const Convergence& cv = report.convergence;
  if (cv.trials.size() < 2) {
    set.notes.push_back("Convergence: not drawn (fewer than two trials)");
    return;
  }
  {
    std::string s = Header(dir.file("convergence_probability.svg"), 980, 640);
    s += "set multiplot layout 2,2\nunset key\nset style fill solid 1.0 noborder\n"
         "set xlabel 'trials'\nset ylabel 'P(held)'\n";
    for (std::size_t k = 0; k < cv.probabilities.size(); ++k) {
      const Convergence::Series& p = cv.probabilities[k];
      const std::string file = dir.file(fmt::format("convergence_p{}.dat", k));
      std::ofstream out(file);
      double lo = 1.0;
      for (std::size_t i = 0; i < cv.trials.size(); ++i) {
        out << cv.trials[i] << ' ' << G(p.value[i]) << ' ' << G(p.lower[i]) << ' ' << G(p.upper[i])
            << '\n';
        if (cv.trials[i] >= cv.trials.back() / 10) lo = std::min(lo, p.lower[i]);
      }
      lo = std::min(lo, report.options.target_probability);
      s += fmt::format("set title {}\nset yrange [{}:1.0005]\n", Q(p.name),
                       G(std::max(0.0, lo - 0.05 * (1.0 - lo))));
      s += fmt::format(
          "plot {0} using 1:3:4 with filledcurves lc rgb '#c9daf0' title '{1:g} % "
          "Clopper-Pearson', "
          "{0} using 1:2 with lines lw 2 lc rgb '#1f4e8c' title 'estimate', "
          "{2} with lines dt 2 lw 1.5 lc rgb '#c0392b' title 'target {2}'\n",
          Q(file), 100.0 * report.options.confidence, G(report.options.target_probability));
    }
    s += "unset multiplot\n";
    Draw(dir, "convergence_probability", "Convergence of the probabilities",
         fmt::format("Each P(held) estimated from the first n stored trials (dark line), with "
                     "its two-sided {:g} % Clopper-Pearson interval (light band), against n; the "
                     "dashed red line is the target probability. The interval is pointwise: "
                     "reading it at many n is not a "
                     "sequential test (docs/reports.md).",
                     100.0 * report.options.confidence),
         s, set);
  }
  if (!cv.percentiles.empty()) {
    std::string s = Header(dir.file("convergence_percentiles.svg"), 980, 640);
    s += "set multiplot layout 2,3\nunset key\nset xlabel 'trials'\n";
    for (std::size_t k = 0; k < cv.percentiles.size(); ++k) {
      const Convergence::Series& p = cv.percentiles[k];
      const std::string file = dir.file(fmt::format("convergence_q{}.dat", k));
      std::ofstream out(file);
      const bool km = p.name.rfind("miss_distance_m", 0) == 0;
      for (std::size_t i = 0; i < cv.trials.size(); ++i) {
        if (std::isfinite(p.value[i])) {
          out << cv.trials[i] << ' ' << G(km ? p.value[i] / 1e3 : p.value[i]) << '\n';
        }
      }
      s += fmt::format("set title {}\nset ylabel {}\n", Q(p.name), Q(km ? "km" : "margin (1)"));
      s += fmt::format("plot {} using 1:2 with lines lw 2 lc rgb '#1f4e8c'\n", Q(file));
    }
    s += "unset multiplot\n";
    Draw(dir, "convergence_percentiles", "Convergence of key percentiles",
         "Percentiles (numpy's linear rule) of the first n stored trials against n: the median "
         "and 99th percentile of the miss distance and the 1st percentile of each margin.",
         s, set);
  }
}

void SensitivityPlots(const TempDir& dir, const Store& store, const Report& report, PlotSet& set) {
  for (const Sensitivity& sens : report.sensitivity) {
    std::vector<std::size_t> order;
    for (std::size_t i = 0; i < sens.rank.coefficients.size(); ++i) {
      if (std::isfinite(sens.rank.coefficients[i])) order.push_back(i);
    }
    if (order.empty()) continue;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return std::abs(sens.rank.coefficients[a]) > std::abs(sens.rank.coefficients[b]);
    });
    if (order.size() > 3) order.resize(3);
    const NumericColumn* y = store.Find(sens.output);
    const bool km = sens.output == "miss_distance_m";
    const std::string id = "scatter_" + sens.output;
    std::string s = Header(dir.file(id + ".svg"), 980, 340);
    s += fmt::format(
        "set multiplot layout 1,{}\nunset key\nset xtics rotate by -30\n"
        "set format x '%.4g'\nset format y '%.4g'\nset ylabel {}\n",
        order.size(), Q(km ? "miss distance (km)" : sens.output + " (1)"));
    std::string inputs;
    for (std::size_t k = 0; k < order.size(); ++k) {
      const NumericColumn& x = store.inputs[order[k]];
      const std::string file = dir.file(fmt::format("{}_{}.dat", id, k));
      std::ofstream out(file);
      for (const std::size_t i : Thin(store.trials())) {
        if (std::isfinite(x.values[i]) && std::isfinite(y->values[i])) {
          out << G(x.values[i]) << ' ' << G(km ? y->values[i] / 1e3 : y->values[i]) << '\n';
        }
      }
      s += fmt::format("set xlabel {}\nset title {}\n",
                       Q(x.name + (x.units.empty() ? "" : " (" + x.units + ")")),
                       Q(fmt::format("SRRC {:.2f}", sens.rank.coefficients[order[k]])));
      if (!km) {
        s += "set arrow 1 from graph 0, first 0 to graph 1, first 0 nohead dt 2 lc rgb '#c0392b'\n";
      }
      s += fmt::format("plot {} using 1:2 with points pt 7 ps 0.3 lc rgb '#1f4e8c'\n", Q(file));
      inputs += (inputs.empty() ? "" : ", ") + x.name;
    }
    s += "unset multiplot\n";
    Draw(dir, id, fmt::format("{} against its strongest inputs", sens.output),
         fmt::format("{} of each trial against the {} inputs with the largest standardized "
                     "rank-regression coefficients (rank R^2 = {:.2f}){}.",
                     sens.output, inputs, sens.rank.r_squared,
                     km ? "" : "; the dashed line is the limit (margin 0)"),
         s, set);
  }
}

// Grouped bars of the first-order and total indices of each output, with
// their bootstrap intervals as error bars.
void SobolPlot(const TempDir& dir, const Report& report, PlotSet& set) {
  if (!report.sobol) return;
  const SobolAnalysis& a = *report.sobol;
  const std::size_t panels = a.outputs.size();
  std::string s =
      Header(dir.file("sobol_indices.svg"), 980, 320 * static_cast<int>((panels + 1) / 2));
  s += fmt::format(
      "set multiplot layout {},2\nset style data histogram\nset style histogram errorbars gap 1 "
      "lw 1\nset style fill solid 0.8 border -1\nset boxwidth 0.9\nset yrange [-0.15:1.25]\n"
      "set ytics 0.2\nset grid ytics\nset xtics rotate by -30 noenhanced\nset key outside top "
      "center horizontal\n"
      "set ylabel 'index (1)'\n",
      (panels + 1) / 2);
  for (std::size_t k = 0; k < panels; ++k) {
    const SobolOutput& so = a.outputs[k];
    const std::string file = dir.file(fmt::format("sobol_{}.dat", k));
    std::ofstream out(file);
    for (std::size_t i = 0; i < a.inputs.size(); ++i) {
      const SobolIndex& f = so.indices.first_order[i];
      const SobolIndex& t = so.indices.total[i];
      out << '"' << a.inputs[i] << "\" " << G(f.estimate) << ' ' << G(f.lower) << ' ' << G(f.upper)
          << ' ' << G(t.estimate) << ' ' << G(t.lower) << ' ' << G(t.upper) << '\n';
    }
    s += fmt::format("set title {}\n", Q(fmt::format("{} ({} rows)", so.output, so.groups_used)));
    s += fmt::format(
        "plot {0} using 2:3:4:xtic(1) title 'first order S_i' lc rgb '#1f4e8c', "
        "'' using 5:6:7 title 'total S_Ti' lc rgb '#e08a2c'\n",
        Q(file));
  }
  s += "unset multiplot\n";
  Draw(dir, "sobol_indices", "Sobol' indices",
       fmt::format("First-order (Saltelli 2010) and total (Jansen) Sobol' indices of each margin "
                   "and the miss distance over the {} design inputs, with bootstrap percentile "
                   "intervals at {:g} % as error bars.",
                   a.inputs.size(), 100.0 * report.options.confidence),
       s, set);
}

std::string ConstraintUnits(const std::string& c) {
  if (c == "heat_rate") return "W/m^2";
  if (c == "dynamic_pressure") return "Pa";
  return "g";
}

}  // namespace

bool RunGnuplot(const std::string& dir, const std::string& script, std::string& error) {
  const char* env = std::getenv("CORRIDOR_GNUPLOT");
  const std::string program = env && *env ? env : "gnuplot";
  const std::string log = dir + "/gnuplot.log";
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  std::vector<char> arg0(program.begin(), program.end());
  arg0.push_back('\0');
  std::vector<char> arg1(script.begin(), script.end());
  arg1.push_back('\0');
  char* argv[] = {arg0.data(), arg1.data(), nullptr};
  pid_t pid = 0;
  const int rc = ::posix_spawnp(&pid, program.c_str(), &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    error = fmt::format("cannot run '{}': {}; install gnuplot (Debian: gnuplot-nox)", program,
                        std::strerror(rc));
    return false;
  }
  int wstatus = 0;
  while (::waitpid(pid, &wstatus, 0) < 0) {
    if (errno != EINTR) {
      error = "waitpid failed";
      return false;
    }
  }
  if (WIFEXITED(wstatus) && WEXITSTATUS(wstatus) == 0) return true;
  std::ifstream in(log);
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str();
  if (text.size() > 400) text = text.substr(0, 400) + "...";
  if (WIFEXITED(wstatus) && WEXITSTATUS(wstatus) == 127) {
    error = fmt::format("cannot run '{}'; install gnuplot (Debian: gnuplot-nox)", program);
  } else {
    error = fmt::format("gnuplot failed: {}", text);
  }
  return false;
}

Bands PercentileBands(const std::vector<const std::vector<double>*>& xs,
                      const std::vector<const std::vector<double>*>& ys, std::size_t points) {
  // Keep, per trajectory, the samples whose x exceeds every earlier x (first
  // passage), so that x is strictly increasing.
  std::vector<std::vector<std::pair<double, double>>> curves;
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (std::size_t t = 0; t < xs.size() && t < ys.size(); ++t) {
    const std::vector<double>& x = *xs[t];
    const std::vector<double>& y = *ys[t];
    std::vector<std::pair<double, double>> c;
    for (std::size_t i = 0; i < x.size() && i < y.size(); ++i) {
      if (!std::isfinite(x[i]) || !std::isfinite(y[i])) continue;
      if (!c.empty() && x[i] <= c.back().first) continue;
      c.emplace_back(x[i], y[i]);
    }
    if (c.size() < 2) continue;
    lo = std::min(lo, c.front().first);
    hi = std::max(hi, c.back().first);
    curves.push_back(std::move(c));
  }
  Bands b;
  if (curves.empty() || points < 2 || !(hi > lo)) return b;
  std::vector<std::size_t> cursor(curves.size(), 0);
  const std::vector<double> percents{0.0, 5.0, 50.0, 95.0, 100.0};
  for (std::size_t k = 0; k < points; ++k) {
    const double g = lo + (hi - lo) * static_cast<double>(k) / static_cast<double>(points - 1);
    std::vector<double> values;
    for (std::size_t t = 0; t < curves.size(); ++t) {
      const auto& c = curves[t];
      if (g < c.front().first || g > c.back().first) continue;
      std::size_t& i = cursor[t];
      while (i + 1 < c.size() && c[i + 1].first < g) ++i;
      const auto& a = c[i];
      const auto& z = c[std::min(i + 1, c.size() - 1)];
      const double w = z.first > a.first ? (g - a.first) / (z.first - a.first) : 0.0;
      values.push_back(a.second + std::clamp(w, 0.0, 1.0) * (z.second - a.second));
    }
    if (values.empty()) continue;
    const std::vector<double> p = Percentiles(values, percents);
    b.grid.push_back(g);
    b.p0.push_back(p[0]);
    b.p5.push_back(p[1]);
    b.p50.push_back(p[2]);
    b.p95.push_back(p[3]);
    b.p100.push_back(p[4]);
    b.count.push_back(values.size());
  }
  return b;
}

PlotSet RenderPlots(const Store& store, const Report& report,
                    const std::vector<CorridorBoundary>& boundaries) {
  PlotSet set;
  TempDir dir;
  if (!dir.ok()) {
    set.notes.push_back("no plots: cannot create a temporary directory");
    return set;
  }
  // Margins.
  for (const char* c : kConstraintNames) {
    const std::string name = std::string("margin_") + c;
    const ConstraintResult* r = report.Constraint(c);
    const double limit = store.Limit(c);
    const std::string caption = fmt::format(
        "margin = 1 - peak / limit{}; negative means the constraint was violated. Held in {} of "
        "{} trials (failed trials count as not held).",
        std::isfinite(limit) ? fmt::format(" (limit {} {})", G(limit), ConstraintUnits(c)) : "",
        r->held, r->trials);
    DistributionPlot(dir, name, fmt::format("{} margin", c), caption, name + " (1)",
                     store.Find(name)->values, {{0.0, "limit"}}, set);
  }
  if (const NumericColumn* miss = store.Find("miss_distance_m")) {
    std::vector<double> km;
    for (const double v : miss->values) km.push_back(v / 1000.0);
    DistributionPlot(dir, "miss_distance", "Miss distance",
                     "Great-circle ground distance from the final point to the target.",
                     "miss distance (km)", km, {}, set);
  }
  if (report.footprint) {
    FootprintPlot(dir, *report.footprint, set);
  } else {
    set.notes.push_back(
        "Terminal footprint: not drawn (no final_latitude_deg / final_longitude_deg of trials "
        "that did not fail)");
  }
  // Time histories and the altitude-speed envelope from trajectories.
  if (store.trajectories.empty()) {
    set.notes.push_back(store.trajectory_trials.empty()
                            ? "Time histories: not drawn (the store keeps no trajectories)"
                            : "Time histories: not drawn (trajectories were not loaded)");
  } else {
    struct Series {
      const char* constraint;
      const char* label;
      std::vector<double> TrajectorySeries::*member;
    };
    const Series series[] = {
        {"heat_rate", "heat rate (W/m^2)", &TrajectorySeries::heat_rate_W_m2},
        {"dynamic_pressure", "dynamic pressure (Pa)", &TrajectorySeries::dynamic_pressure_Pa},
        {"normal_load", "normal load (g)", &TrajectorySeries::normal_load_g}};
    for (const Series& s : series) {
      std::vector<const std::vector<double>*> xs;
      std::vector<const std::vector<double>*> ys;
      for (const TrajectorySeries& t : store.trajectories) {
        if ((t.*s.member).empty()) continue;
        xs.push_back(&t.time_s);
        ys.push_back(&(t.*s.member));
      }
      const Bands b = PercentileBands(xs, ys, 300);
      BandsPlot(dir, std::string("history_") + s.constraint,
                fmt::format("{} against time", s.label),
                fmt::format("Percentile bands over {} stored trajectories, interpolated on a "
                            "common time grid; at each time only trajectories still flying "
                            "count. The dashed line is the limit.",
                            xs.size()),
                "time (s)", s.label, b, store.Limit(s.constraint), 1.0, set);
    }
    CorridorPlot(dir, store, true, boundaries, set);
    CorridorPlot(dir, store, false, boundaries, set);
    GroundTrackPlot(dir, store, set);
  }
  ConvergencePlots(dir, report, set);
  SensitivityPlots(dir, store, report, set);
  SobolPlot(dir, report, set);
  // Solver times.
  if (store.cycles) {
    std::vector<std::pair<std::string, std::vector<double>>> series;
    for (const char* name : {"reference_solve_s", "tracking_solve_s"}) {
      if (const NumericColumn* c = store.cycles->Find(name)) series.emplace_back(name, c->values);
    }
    if (!series.empty()) {
      CdfCurves(dir, "solver_cycles", "Guidance-cycle solve times",
                fmt::format("Distribution of the solve time of each of the {} guidance cycles "
                            "stored in /cycles; the dotted line marks 99 %.",
                            store.cycles->rows),
                "solve time (s)", series, set);
    }
  }
  {
    std::vector<std::pair<std::string, std::vector<double>>> series;
    for (const char* name : {"solver_time_max_s", "solver_time_total_s"}) {
      if (const NumericColumn* c = store.Find(name)) series.emplace_back(name, c->values);
    }
    if (!series.empty()) {
      CdfCurves(dir, "solver_trials", "Per-trial solver times",
                "Distribution over trials of the longest single solve and of the total solver "
                "time per trial; the dotted line marks 99 %.",
                "time (s)", series, set);
    }
  }
  return set;
}

}  // namespace corridor::reports
