#pragma once
// Optimal tracking guidance (Wang 2018, Problems 6.1 and 6.2): a convex QCQP
// over the remaining horizon that steers the state error about a reference.
//
// With the reference (x_r, u_r) on a grid over [t_k, tf] and the error
// dx = x - x_r, du = u - u_r, the error dynamics are the transcription's
// interval models (core/scp/transcription.h; with the exact one the bank rate
// held on each interval, the nonlinear flight and its sensitivities
// propagated from each node) about the linearization trajectory, including
// that trajectory's own defects, so that reference + dx is the nominal
// model's prediction of the flight. The QCQP
//   minimize   dx_M' P dx_M + sum_i w_i dt (dx_i' Q dx_i + R du_i^2) + W sum_i s_i
// (Q diagonal: state_weight on the six flight states, bank_state_weight on
// the bank; P = terminal_weight on all seven states)
// (states dimensionless, dt in the dimensionless time unit, the bank-rate
// error du in rad/s)
//   subject to dx_0 = x(t_k) - x_r(t_k), the error dynamics,
//              linearized path constraints
//                p(x_r) + grad p . dx <= (1 - margin_p) p_max (1 + s_i), s_i >= 0,
//              |sigma_r + dsigma| <= sigma_max, |u_r + du| <= u_max,
//              |dsigma| <= the bank-error bound,
//              sign(sigma_r + dsigma) = sign(sigma_r) (optional, default on),
//              ||dx_i ./ epsilon|| <= 1 (the state-error tolerance),
// is solved by Corridor's solver, the quadratic cost as its diagonal
// quadratic objective (socp::Problem::quadratic) and the rest as cones. Its
// bank history is applied on [t_k, t_k+1].
//
// That is Corridor's law (TrackingLaw::kCorridor). The printed law
// (TrackingLaw::kPrinted, Problem 6.1 with the bank angle as the control) is
// the same problem with these changes: the bank error dsigma_0 at the first
// node is a decision (not the measured bank), the bank-rate bound and the
// bank-rate weight are dropped, R weights the bank error (rad), Q and P
// weight the six flight states only, and the bank-sign constraint (when on)
// holds at the first node too:
//   minimize   P |dx_M|^2 + sum_i w_i dt (Q |dx_i|^2 + R dsigma_i^2) + W sum_i s_i
// (dx the six flight states). The bank rate stays in the transcription only
// as the slope between the bank nodes; the last node's rate error, which no
// constraint uses then, is fixed at zero.

#include <optional>

#include "core/mission/mission.h"
#include "core/scp/scp.h"

namespace corridor::guidance {

// The default bank-error bounds (TrackingSettings::bank_error_max_deg), in
// degrees. Offline guidance tracks one fixed reference for the whole flight
// and needs room to correct a dispersion away from it; online guidance
// re-plans its reference from the flown state every cycle, so the correction
// stays small, and a wider bound only lets the last open-loop cycle bank
// harder (measurements: docs/guidance.md, "Exact discretization as the
// default").
inline constexpr double kOfflineBankErrorMaxDeg = 40.0;
inline constexpr double kOnlineBankErrorMaxDeg = 20.0;

// Which tracking problem SolveTracking poses (see the header comment).
enum class TrackingLaw { kCorridor, kPrinted };
const char* ToString(TrackingLaw law);

// The printed law's weights (Wang 2018, Section 6.5: P = 50 I, Q = I, R = 1),
// in the units this law measures them in: the six flight states
// dimensionless, the bank error in rad, the time dimensionless.
inline constexpr double kPrintedTerminalWeight = 50.0;
inline constexpr double kPrintedStateWeight = 1.0;
inline constexpr double kPrintedControlWeight = 1.0;

// The range of every numeric field is declared once in
// core/guidance/settings_ranges.h; Validate() and the guidance-block parser
// (ParseClosedLoopSettings) check it.
struct TrackingSettings {
  // The tracking problem. ApplyTrackingLaw() sets it together with the law's
  // weights; assigning it alone keeps the weights as they are.
  TrackingLaw law = TrackingLaw::kCorridor;
  // P, with the states in the optimizer's dimensionless units and R on the
  // bank rate in rad/s (the seed's 50 I is in its own, unstated units). The
  // choice of 500 is measured in docs/guidance.md.
  double terminal_weight = 500.0;
  // Q on the six flight states (altitude, longitude, latitude, speed,
  // flight-path and heading angle), all dimensionless.
  double state_weight = 1.0;
  // Q's entry for the bank angle, which is both a state and, through its rate,
  // the control. An error of a few degrees of bank is 1e4 times costlier in
  // radians than kilometres of position in the dimensionless units, so the
  // bank is weighted 100 times lighter than the flight states; the
  // bank-error bound below keeps the correction small (docs/guidance.md).
  double bank_state_weight = 0.01;
  // R: on the bank-rate error in rad/s (Corridor's law), on the bank error
  // in rad (the printed law, which ignores bank_state_weight).
  double control_weight = 1.0;
  // The state-error tolerance epsilon of the six flight states, in user units
  // (the bank entry is ignored: see bank_error_max_deg).
  scp::StateVectorSi error_tolerance = {20e3, 5.0, 5.0, 1000.0, 20.0, 30.0, 90.0};
  // The bank-error bound |dsigma| <= bank_error_max_deg, which keeps the
  // correction where the linearization about the reference holds. Unset:
  // kOfflineBankErrorMaxDeg under offline guidance, kOnlineBankErrorMaxDeg
  // under online guidance and in a standalone SolveTracking (see below).
  std::optional<double> bank_error_max_deg;
  // Path constraints are softened with a slack s_i >= 0 per node
  // (p / p_max <= 1 + s_i) penalized by this weight, so the QCQP stays
  // feasible when a dispersion makes a limit unattainable and then minimizes
  // the excess instead of failing. 100 rather than 1000: the same campaign
  // outcomes with far fewer tracking QCQPs ending other than optimal (the
  // slack of a limit active at the heat-rate peak is where the interior
  // point stalls; docs/performance.md, part 6).
  double path_slack_weight = 100.0;
  // The linearized path constraints hold each limit scaled by (1 - margin).
  // Guidance predicts heat rate, dynamic pressure and load with the nominal
  // density and aerodynamics, and applies each plan open loop for a whole
  // cycle (80 s by default). The defaults match the Table 6.1 envelope of
  // +-5 % on density, CL and CD: q and n scale with the density (and the
  // coefficients) directly, the heat rate with its square root (halved to
  // 2.5 %). Measurements: docs/guidance.md.
  struct PathMargin {
    double heat_rate = 0.025;
    double dynamic_pressure = 0.05;
    double normal_load = 0.05;
  } path_margin;
  // Keep the commanded bank on the reference's side of zero (not at the
  // fixed first node). The vertical lift goes with cos(sigma), which the
  // linearization replaces by its tangent at the reference bank; across zero
  // that tangent predicts a gain of vertical lift where the vehicle loses it
  // (from -10 deg to +10 deg the model expects 6 % of the lift upward, the
  // flight gets none), and a lift-deficient vehicle then sinks while the law
  // keeps "climbing". With the sign held, full lift up is the extreme the law
  // can command and its prediction keeps the right sign. The bank reversals
  // stay those of the reference (measured effect: docs/guidance.md).
  bool keep_reference_bank_sign = true;
  // The discretization of the error dynamics (see core/scp/transcription.h).
  // With the exact one the plan's bank is piecewise linear between the
  // tracking nodes, which is what BankCommandOf hands the plant.
  // ClosedLoopGuidance sets it to the reference's.
  scp::Discretization discretization = scp::Discretization::kExact;
  socp::Settings solver;
  // When set, every tracking problem that does not end "optimal" is written
  // there as CBF (tracking_t<time>.cbf) so that it can be replayed with
  // `corridor socp`.
  std::string export_directory;
  void Validate() const;
};

// Sets settings.law and that law's weights: Corridor's (the defaults of
// TrackingSettings: P 500, Q 1, bank Q 0.01, R 1) or the printed ones
// (kPrinted*Weight); every other field is left as it is.
void ApplyTrackingLaw(TrackingSettings& settings, TrackingLaw law);

// `reference` resampled onto `intervals` equal steps over [t0, tf]: the
// states by linear interpolation, and the bank rates by linear interpolation
// (trapezoid) or, for an exactly discretized reference (rates held on each
// interval, the bank piecewise linear), as the average held rate over each new
// interval, so that the resampled rates carry the bank from node to node as the
// reference's do (exactly where the grids align).
scp::NodeTrajectory Resample(const scp::NodeTrajectory& reference, double t0_s, double tf_s,
                             int intervals, scp::Discretization discretization);

struct TrackingResult {
  socp::Status status = socp::Status::kUnsolved;
  bool usable = false;
  int iterations = 0;
  double solve_time_s = 0.0;
  scp::NodeTrajectory plan;  // reference + correction on the tracking grid
};

// Solves the tracking QCQP from the (navigated) state `x_now` (dimensionless
// 7-state, bank included) about `reference`, which must already be on the
// tracking grid starting at the current time.
//
// The error dynamics and the path constraints are linearized about
// `linearization` when given (a trajectory on the same grid, typically the
// previous cycle's plan), else about the reference; either way the cost, the
// bank-error bound and the state-error tolerance measure the distance to the
// reference. Linearizing about the plan keeps the model valid when the
// flight has drifted far from the reference (see ClosedLoopSettings).
TrackingResult SolveTracking(const models::EntryModel& model, const scp::NodeTrajectory& reference,
                             const models::Vector7& x_now, const mission::Limits& limits,
                             const TrackingSettings& settings,
                             const scp::NodeTrajectory* linearization = nullptr);

}  // namespace corridor::guidance
