#include "core/guidance/tracking.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/common/error.h"
#include "core/guidance/settings_ranges.h"
#include "core/solver/cbf.h"
#include "core/solver/problem_builder.h"

#include <filesystem>

namespace corridor::guidance {

using models::kDegToRad;
using models::Vector7;

const char* ToString(TrackingLaw law) {
  return law == TrackingLaw::kPrinted ? "printed" : "corridor";
}

void ApplyTrackingLaw(TrackingSettings& s, TrackingLaw law) {
  const TrackingSettings corridor;
  s.law = law;
  const bool printed = law == TrackingLaw::kPrinted;
  s.terminal_weight = printed ? kPrintedTerminalWeight : corridor.terminal_weight;
  s.state_weight = printed ? kPrintedStateWeight : corridor.state_weight;
  s.control_weight = printed ? kPrintedControlWeight : corridor.control_weight;
  s.bank_state_weight = corridor.bank_state_weight;  // unused by the printed law
}

namespace {

constexpr TrackingRealSetting kRealSettings[] = {
    {"terminal_weight", &TrackingSettings::terminal_weight, 0.0, 1e9},
    {"state_weight", &TrackingSettings::state_weight, 0.0, 1e9},
    {"bank_state_weight", &TrackingSettings::bank_state_weight, 0.0, 1e9},
    {"control_weight", &TrackingSettings::control_weight, 1e-12, 1e9},
    {"path_slack_weight", &TrackingSettings::path_slack_weight, 1e-6, 1e12},
};

constexpr TrackingOptionalSetting kOptionalSettings[] = {
    {"bank_error_max_deg", &TrackingSettings::bank_error_max_deg, 1e-3, 180.0},
};

constexpr PathMarginSetting kPathMarginSettings[] = {
    {"heat_rate", &TrackingSettings::PathMargin::heat_rate, 0.0, 0.5},
    {"dynamic_pressure", &TrackingSettings::PathMargin::dynamic_pressure, 0.0, 0.5},
    {"normal_load", &TrackingSettings::PathMargin::normal_load, 0.0, 0.5},
};

}  // namespace

std::span<const TrackingRealSetting> TrackingRealSettings() { return kRealSettings; }
std::span<const TrackingOptionalSetting> TrackingOptionalSettings() { return kOptionalSettings; }
std::span<const PathMarginSetting> PathMarginSettings() { return kPathMarginSettings; }

void TrackingSettings::Validate() const {
  for (const TrackingRealSetting& d : kRealSettings) CheckSetting("TrackingSettings", *this, d);
  for (const TrackingOptionalSetting& d : kOptionalSettings)
    CheckSetting("TrackingSettings", *this, d);
  for (const PathMarginSetting& d : kPathMarginSettings)
    CheckSetting("TrackingSettings", path_margin, d, "path_margin.");
  for (double e : error_tolerance) {
    if (!(e >= kErrorToleranceMin && e <= kErrorToleranceMax)) {
      throw ApiError(
          fmt::format("TrackingSettings: error_tolerance entries must be in [{:g}, {:g}]",
                      kErrorToleranceMin, kErrorToleranceMax));
    }
  }
  solver.Validate();
}

namespace {

// The time average over [a, b] of the piecewise-constant bank rate of an
// exactly discretized trajectory (u_k held on [t_k, t_k+1], the last rate
// held beyond the grid, the first before it).
double AverageHeldRate(const scp::NodeTrajectory& r, double a, double b) {
  const std::size_t last = r.size() - 2;  // the last interval
  double integral = 0.0;
  for (std::size_t k = 0; k <= last; ++k) {
    const double lo = k == 0 ? -std::numeric_limits<double>::infinity() : r.time_s[k];
    const double hi = k == last ? std::numeric_limits<double>::infinity() : r.time_s[k + 1];
    const double overlap = std::min(b, hi) - std::max(a, lo);
    if (overlap > 0.0) integral += overlap * r.u[k];
  }
  return integral / (b - a);
}

}  // namespace

scp::NodeTrajectory Resample(const scp::NodeTrajectory& reference, double t0_s, double tf_s,
                             int intervals, scp::Discretization discretization) {
  if (reference.size() < 2 || intervals < 1)
    throw ApiError("Resample: needs 2+ nodes and 1+ intervals");
  scp::NodeTrajectory out;
  const double dt = (tf_s - t0_s) / intervals;
  std::size_t k = 0;
  for (int i = 0; i <= intervals; ++i) {
    const double t = i == intervals ? tf_s : t0_s + dt * i;
    while (k + 2 < reference.size() && reference.time_s[k + 1] < t) ++k;
    const double ta = reference.time_s[k], tb = reference.time_s[k + 1];
    const double w = std::clamp((t - ta) / (tb - ta), 0.0, 1.0);
    out.time_s.push_back(t);
    out.x.push_back(reference.x[k] + w * (reference.x[k + 1] - reference.x[k]));
    out.u.push_back(reference.u[k] + w * (reference.u[k + 1] - reference.u[k]));
  }
  if (discretization == scp::Discretization::kExact) {
    for (int i = 0; i < intervals; ++i) {
      const auto k2 = static_cast<std::size_t>(i);
      out.u[k2] = AverageHeldRate(reference, out.time_s[k2], out.time_s[k2 + 1]);
    }
  }
  return out;
}

TrackingResult SolveTracking(const models::EntryModel& model, const scp::NodeTrajectory& ref,
                             const Vector7& x_now, const mission::Limits& limits,
                             const TrackingSettings& settings,
                             const scp::NodeTrajectory* linearization) {
  const models::Scaling& s = model.scaling();
  const bool printed = settings.law == TrackingLaw::kPrinted;
  const int nodes = static_cast<int>(ref.size());
  const int m = nodes - 1;
  if (m < 1) throw ApiError("SolveTracking: the reference needs at least two nodes");
  // The trajectory the error dynamics and path constraints are linearized
  // about: the reference itself, or the given one (on the same grid). The
  // cost and the error bounds always measure the distance to the reference,
  // through the offsets lin - ref.
  const scp::NodeTrajectory& lin = linearization ? *linearization : ref;
  if (lin.size() != ref.size()) {
    throw ApiError("SolveTracking: the linearization trajectory must be on the reference's grid");
  }
  std::vector<Vector7> off(static_cast<std::size_t>(nodes));
  std::vector<double> uoff(static_cast<std::size_t>(nodes));
  for (std::size_t k = 0; k < off.size(); ++k) {
    off[k] = lin.x[k] - ref.x[k];
    uoff[k] = lin.u[k] - ref.u[k];
  }
  const double dt = s.TimeToScaled(ref.time_s[1] - ref.time_s[0]);
  // Variables: dx_i (7), du_i (1) measured from the linearization trajectory,
  // and the path-constraint slacks.
  socp::ProblemBuilder b;
  const scp::NodeVariables v(b, nodes);
  const int slack = b.AddVariables(nodes);
  const scp::Offset about{&lin.x, &lin.u};
  auto entry = [](double constant, std::initializer_list<std::pair<int, double>> terms) {
    socp::AffineExpression e(constant);
    for (const auto& [col, c] : terms) e.Add(col, c);
    return e;
  };
  auto le = [&](std::initializer_list<std::pair<int, double>> terms, double rhs) {
    b.AddInequality(entry(-rhs, terms));
  };
  // The linearization (interval models and path values), checked before
  // anything is built from it.
  scp::DiscretizationOptions options;
  options.kind = settings.discretization;
  options.linearize_rotation = true;
  const std::vector<scp::IntervalDynamics> dynamics =
      scp::Discretize(model, lin.x, lin.u, dt, options);
  std::vector<models::PathValues> path(static_cast<std::size_t>(nodes));
  for (std::size_t k = 0; k < path.size(); ++k) path[k] = model.Path(lin.x[k]);
  if (!x_now.allFinite() || !scp::LinearizationFinite(dynamics, path)) {
    TrackingResult failed;  // no QCQP to solve: a failed cycle, not an API error
    failed.status = socp::Status::kNumericalError;
    return failed;
  }
  // Initial error: the measured state; under the printed law the first
  // node's bank is a decision, so only the six flight states are fixed.
  const Vector7 e0 = x_now - lin.x[0];
  for (int j = 0; j < (printed ? 6 : 7); ++j) b.AddEquality(entry(-e0[j], {{v.state(0, j), 1.0}}));
  // Under the printed law the last node's bank rate enters no constraint
  // (exact: the rate is held on the interval after a node) or only a null
  // direction of the trapezoid's bank rows; it is fixed at the linearization's.
  if (printed) b.AddEquality(entry(0.0, {{v.bank_rate(m), 1.0}}));
  // The error dynamics: the transcription's interval models about the
  // linearization trajectory, whose own defects they include, so that the
  // plan lin + dx is the model's prediction of the flight.
  scp::AddDynamics(b, v, dynamics, options.kind, dt, about);
  // Orthant rows.
  const double lim[3] = {limits.heat_rate_W_m2 * (1.0 - settings.path_margin.heat_rate),
                         limits.dynamic_pressure_Pa * (1.0 - settings.path_margin.dynamic_pressure),
                         limits.normal_load_g * (1.0 - settings.path_margin.normal_load)};
  const double sigma_max = limits.bank_max_deg * kDegToRad;
  const double rate_max = limits.bank_rate_max_deg_s * kDegToRad * s.time_s();
  const double bank_error_max =
      settings.bank_error_max_deg.value_or(kOnlineBankErrorMaxDeg) * kDegToRad;
  for (int i = 0; i < nodes; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const int sigma = v.state(i, models::kSigma);
    scp::AddPathLimits(b, v, i, path[k], lin.x[k], lim, slack + i, about);
    le({{slack + i, -1.0}}, 0.0);
    // The bank bounds and the bank's sign bind the decisions only. Under
    // Corridor's law the first node's bank is the measured state, fixed by
    // the initial equality: a bound on it would only make the QCQP infeasible
    // when the measured bank is outside it, or pin a cone entry at a tiny
    // fixed value the interior point cannot move when it is just inside
    // (100-iteration stalls, docs/performance.md, part 6). Under the printed
    // law the first node's bank is a decision and is bounded too.
    if (i > 0 || printed) {
      le({{sigma, 1.0}}, bank_error_max - off[k][models::kSigma]);
      le({{sigma, -1.0}}, bank_error_max + off[k][models::kSigma]);
      le({{sigma, 1.0}}, sigma_max - lin.x[k][models::kSigma]);
      le({{sigma, -1.0}}, sigma_max + lin.x[k][models::kSigma]);
      // The bank stays on the reference's side of zero (see TrackingSettings).
      if (settings.keep_reference_bank_sign) {
        if (ref.x[k][models::kSigma] >= 0.0) {
          le({{sigma, -1.0}}, lin.x[k][models::kSigma]);
        } else {
          le({{sigma, 1.0}}, -lin.x[k][models::kSigma]);
        }
      }
    }
    if (!printed) {
      le({{v.bank_rate(i), 1.0}}, rate_max - lin.u[k]);
      le({{v.bank_rate(i), -1.0}}, rate_max + lin.u[k]);
    }
  }
  Vector7 eps;
  for (int j = 0; j < 7; ++j) {
    eps[j] = j == 0 ? settings.error_tolerance[0] / s.length_m()
                    : (j == 3 ? settings.error_tolerance[3] / s.speed_m_s()
                              : settings.error_tolerance[static_cast<std::size_t>(j)] * kDegToRad);
  }
  // State-error tolerance ||dx_i ./ eps|| <= 1 on the six flight states (not
  // at the fixed first node).
  for (int i = 1; i < nodes; ++i) {
    const auto k = static_cast<std::size_t>(i);
    std::vector<socp::AffineExpression> cone{socp::AffineExpression(1.0)};
    for (int j = 0; j < 6; ++j)
      cone.push_back(entry(off[k][j] / eps[j], {{v.state(i, j), 1.0 / eps[j]}}));
    b.AddSecondOrderCone(cone);
  }
  // The cost, as squared terms of the solver's quadratic objective (no
  // epigraph cones): the running cost w dt (Q |e_i|^2 + R r_i^2) with e_i the
  // state error from the reference and r_i the bank-rate error (rad/s: the
  // scaled rate divided by the time unit; the states in the optimizer's
  // dimensionless units; trapezoid weights w), and the terminal cost P
  // |e_M|^2. Under the printed law the running cost is w dt (Q |e_i|^2 + R
  // sigma_err_i^2) with e_i the six flight states, and P weighs those six.
  const double bank_weight = printed ? settings.control_weight : settings.bank_state_weight;
  const double time_unit = s.time_s();
  for (int i = 0; i < nodes; ++i) {
    const double w = (i == 0 || i == m ? 0.5 : 1.0) * dt;
    const auto k = static_cast<std::size_t>(i);
    for (int j = 0; j < 7; ++j) {
      const double weight = w * (j == models::kSigma ? bank_weight : settings.state_weight);
      b.AddSquaredTerm(entry(off[k][j], {{v.state(i, j), 1.0}}), weight);
    }
    if (!printed) {
      b.AddSquaredTerm(entry(uoff[k] / time_unit, {{v.bank_rate(i), 1.0 / time_unit}}),
                       w * settings.control_weight);
    }
  }
  for (int j = 0; j < (printed ? 6 : 7); ++j)
    b.AddSquaredTerm(entry(off.back()[j], {{v.state(m, j), 1.0}}), settings.terminal_weight);
  socp::AffineExpression objective;
  for (int i = 0; i < nodes; ++i) objective.Add(slack + i, settings.path_slack_weight);
  b.AddObjective(objective);
  const socp::Problem prob = b.Build();
  const int n = b.num_variables();
  TrackingResult out;
  const socp::Result r = socp::Solve(prob, settings.solver);
  if (!settings.export_directory.empty() && r.status != socp::Status::kOptimal) {
    std::filesystem::create_directories(settings.export_directory);
    socp::WriteCbfFile(
        socp::FromProblem(prob),
        fmt::format("{}/tracking_t{:07.1f}.cbf", settings.export_directory, ref.time_s[0]));
  }
  out.status = r.status;
  out.iterations = r.iterations;
  out.solve_time_s = r.setup_time_s + r.solve_time_s;
  out.usable = scp::UsableSolution(r) && r.x.size() == n;
  if (!out.usable) return out;
  out.plan = lin;
  for (int i = 0; i < nodes; ++i) {
    const auto k = static_cast<std::size_t>(i);
    for (int j = 0; j < 7; ++j) out.plan.x[k][j] += r.x[v.state(i, j)];
    out.plan.u[k] += r.x[v.bank_rate(i)];
  }
  return out;
}

}  // namespace corridor::guidance
