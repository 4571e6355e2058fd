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
  if (!run_gnuplot(dir.path(), script_path, error)) {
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
  WriteHistogramData(dir.file(id + "_hist.dat"), histogram(finite, bins));
  WriteCdfData(dir.file(id + "_cdf.dat"), empirical_cdf(finite));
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

void FootprintPlot(const TempDir& dir, const Footprint& f, PlotSet& set) {
  {
    std::ofstream out(dir.file("footprint_points.dat"));
    for (const std::size_t i : Thin(f.count)) {
      out << G(f.east_km[i]) << ' ' << G(f.north_km[i]) << '\n';
    }
  }
  {
    std::ofstream out(dir.file("footprint_ellipse.dat"));
    const double a = f.orientation_deg * std::numbers::pi / 180.0;
    for (int k = 0; k <= 180; ++k) {
      const double t = 2.0 * std::numbers::pi * k / 180.0;
      const double u = f.semi_major_km * std::cos(t);
      const double v = f.semi_minor_km * std::sin(t);
      out << G(f.mean_east_km + u * std::cos(a) - v * std::sin(a)) << ' '
          << G(f.mean_north_km + u * std::sin(a) + v * std::cos(a)) << '\n';
    }
  }
  std::string s = Header(dir.file("footprint.svg"), 720, 620);
  s += "set size ratio -1\nset xlabel 'east of target (km)'\nset ylabel 'north of target (km)'\n";
  s += "set title 'Terminal footprint'\n";
  const bool ellipse = std::isfinite(f.semi_major_km);
  s += fmt::format("plot {} using 1:2 with points pt 7 ps 0.35 lc rgb '#5b8fd1' title 'trials'",
                   Q(dir.file("footprint_points.dat")));
  if (ellipse) {
    s += fmt::format(", {} using 1:2 with lines lw 2 lc rgb '#c0392b' title '{} % ellipse'",
                     Q(dir.file("footprint_ellipse.dat")), G(100.0 * f.probability));
  }
  s += fmt::format(", '-' using 1:2 with points pt 3 ps 2.5 lw 2 lc rgb '#111111' title {}\n",
                   Q(f.has_target ? "target" : "mean point (no target in store)"));
  s += f.has_target ? "0 0\ne\n" : fmt::format("{} {}\ne\n", G(f.mean_east_km), G(f.mean_north_km));
  const std::string caption = fmt::format(
      "Final positions of the {} trials that did not fail, east/north of the target in a local "
      "plane (R = {} km). The ellipse holds {} % of a normal distribution with the sample mean "
      "and covariance: semi-axes {:.3g} km and {:.3g} km, major axis {:.1f} deg from east.",
      f.count, G(kFootprintRadiusKm), G(100.0 * f.probability), f.semi_major_km, f.semi_minor_km,
      f.orientation_deg);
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
    if (finite.empty()) continue;
    for (const double v : finite) all_positive = all_positive && v > 0.0;
    const std::string file = dir.file(fmt::format("{}_{}.dat", id, k++));
    WriteCdfData(file, empirical_cdf(finite));
    const double p99 = percentiles(finite, std::vector<double>{99.0}).front();
    plot += fmt::format("{}{} using 1:2 with steps lw 2 title {}", plot.empty() ? "" : ", ",
                        Q(file), Q(fmt::format("{} (p99 {:.4g} s)", name, p99)));
  }
  if (plot.empty()) {
    set.notes.push_back(fmt::format("{}: not drawn (no finite values)", title));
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

std::string ConstraintUnits(const std::string& c) {
  if (c == "heat_rate") return "W/m^2";
  if (c == "dynamic_pressure") return "Pa";
  return "g";
}

}  // namespace

bool run_gnuplot(const std::string& dir, const std::string& script, std::string& error) {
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

Bands percentile_bands(const std::vector<const std::vector<double>*>& xs,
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
    const std::vector<double> p = percentiles(values, percents);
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

PlotSet render_plots(const Store& store, const Report& report) {
  PlotSet set;
  TempDir dir;
  if (!dir.ok()) {
    set.notes.push_back("no plots: cannot create a temporary directory");
    return set;
  }
  // Margins.
  for (const char* c : kConstraintNames) {
    const std::string name = std::string("margin_") + c;
    const ConstraintResult* r = report.constraint(c);
    const double limit = store.limit(c);
    const std::string caption = fmt::format(
        "margin = 1 - peak / limit{}; negative means the constraint was violated. Held in {} of "
        "{} trials (failed trials count as not held).",
        std::isfinite(limit) ? fmt::format(" (limit {} {})", G(limit), ConstraintUnits(c)) : "",
        r->held, r->trials);
    DistributionPlot(dir, name, fmt::format("{} margin", c), caption, name + " (1)",
                     store.find(name)->values, {{0.0, "limit"}}, set);
  }
  if (const NumericColumn* miss = store.find("miss_distance_m")) {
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
      const Bands b = percentile_bands(xs, ys, 300);
      BandsPlot(dir, std::string("history_") + s.constraint,
                fmt::format("{} against time", s.label),
                fmt::format("Percentile bands over {} stored trajectories, interpolated on a "
                            "common time grid; at each time only trajectories still flying "
                            "count. The dashed line is the limit.",
                            xs.size()),
                "time (s)", s.label, b, store.limit(s.constraint), 1.0, set);
    }
    std::vector<std::vector<double>> negated;
    negated.reserve(store.trajectories.size());
    std::vector<const std::vector<double>*> ys;
    for (const TrajectorySeries& t : store.trajectories) {
      if (t.speed_m_s.empty() || t.altitude_m.empty()) continue;
      std::vector<double> n;
      for (const double v : t.speed_m_s) n.push_back(-v / 1000.0);
      negated.push_back(std::move(n));
      ys.push_back(&t.altitude_m);
    }
    std::vector<const std::vector<double>*> xs;
    for (const auto& n : negated) xs.push_back(&n);
    Bands b = percentile_bands(xs, ys, 300);
    for (double& v : b.p0) v /= 1000.0;
    for (double& v : b.p5) v /= 1000.0;
    for (double& v : b.p50) v /= 1000.0;
    for (double& v : b.p95) v /= 1000.0;
    for (double& v : b.p100) v /= 1000.0;
    BandsPlot(dir, "altitude_speed", "Altitude against speed",
              fmt::format("Altitude percentile bands over {} stored trajectories against speed "
                          "(each trajectory taken at the first time it slows to each speed).",
                          xs.size()),
              "speed (km/s)", "altitude (km)", b, std::numeric_limits<double>::quiet_NaN(), -1.0,
              set);
  }
  // Solver times.
  if (store.cycles) {
    std::vector<std::pair<std::string, std::vector<double>>> series;
    for (const char* name : {"reference_solve_s", "tracking_solve_s"}) {
      if (const NumericColumn* c = store.cycles->find(name)) series.emplace_back(name, c->values);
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
      if (const NumericColumn* c = store.find(name)) series.emplace_back(name, c->values);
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
