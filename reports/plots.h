#pragma once
// The report's pictures, drawn by gnuplot (Debian's gnuplot-nox) as SVG.
//
// Each plot is produced by writing its data and a generated gnuplot script to
// a private temporary directory and running `gnuplot SCRIPT` as a subprocess
// (no shell is involved). The SVG text is returned so that the HTML page can
// embed it inline and open offline. The gnuplot program is found on PATH, or
// taken from the CORRIDOR_GNUPLOT environment variable when that is set.
//
// Plots are a convenience, not a result: when gnuplot is missing or fails,
// RenderPlots returns the plots it could draw and one note per plot it could
// not, and the report's numbers are unaffected.

#include <string>
#include <vector>

#include "reports/report.h"
#include "reports/store_reader.h"

namespace corridor::reports {

struct Plot {
  // A stable identifier, also the SVG element's id in the page
  // ("margin_heat_rate", "footprint", "history_heat_rate", ...).
  std::string id;
  std::string title;
  // One or two sentences saying what the plot shows and how it was made.
  std::string caption;
  // The SVG document without its XML prolog, ready to be inlined in HTML.
  std::string svg;
};

struct PlotSet {
  std::vector<Plot> plots;
  // Why plots are missing (no gnuplot, no trajectories, ...).
  std::vector<std::string> notes;
};

// A path-constraint boundary in the altitude-speed plane: the altitude at
// which the constraint reaches its limit at each speed, on the nominal
// mission models (cli/report_command.cc computes it from the store's
// mission). Flight below the curve violates the limit.
struct CorridorBoundary {
  std::string name;  // "heat rate 1.52e+06 W/m^2", ...
  std::vector<double> speed_m_s;
  std::vector<double> altitude_m;
};

// Draws every plot the store allows: histogram and CDF of each margin with
// its limit (margin 0), the miss-distance distribution, the terminal
// footprint with its covariance ellipse, time-history percentile bands of heat
// rate, dynamic pressure and normal load against their limits and the
// altitude-speed envelope (from the trajectories loaded into `store`), and
// solver-time distributions (from /cycles, and the per-trial solver columns).
// Also: the entry corridor (altitude against speed and against time, bands
// plus a thin fan of trials with the worst stored trial highlighted, the
// boundaries as curves and the target altitude), the ground track, the
// footprint in downrange/crossrange with its containment circles, the
// convergence of each probability and key percentile with the trial count,
// and scatter plots of each margin and the miss distance against the
// inputs with the largest rank-regression coefficients.
PlotSet RenderPlots(const Store& store, const Report& report,
                    const std::vector<CorridorBoundary>& boundaries = {});

// Runs gnuplot on `script` in directory `dir` and returns true on success;
// `error` receives gnuplot's messages (or why it could not be started).
bool RunGnuplot(const std::string& dir, const std::string& script, std::string& error);

// Percentile bands of series y(t) over a set of trajectories, on a common
// grid. At each grid point, the trajectories still flying there (grid value
// within their time span) are interpolated linearly and the band values are
// the Percentiles (numpy's linear rule) over them; points where none flies
// are dropped.
struct Bands {
  std::vector<double> grid;
  std::vector<double> p0, p5, p50, p95, p100;
  std::vector<std::size_t> count;
};

// Bands of y against x for each trajectory's (x_i, y_i) samples. x must be
// increasing within a trajectory for the interpolation (time is); samples of
// trajectories whose x is not increasing are used up to the first decrease.
Bands PercentileBands(const std::vector<const std::vector<double>*>& xs,
                      const std::vector<const std::vector<double>*>& ys, std::size_t points);

}  // namespace corridor::reports
