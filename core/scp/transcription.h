#pragma once
// The transcription of the 7-state bank-rate model (Wang 2018, Eqs.
// 5.17-5.20) into the rows of a convex subproblem, shared by the trajectory
// optimizer (Problems 5.x, core/scp/scp.cc) and the tracking QCQP (Problems
// 6.1 and 6.2, core/guidance/tracking.cc).
//
// Grid: nodes t_0 < ... < t_N, equal steps dt (dimensionless time). The
// variables of node i are its 7-state and its bank rate u_i; NodeVariables
// names them on a socp::ProblemBuilder. A subproblem may measure its
// variables from an offset trajectory (x_i = offset_i + z_i; the tracking law's
// error variables) or absolutely (offset zero; the optimizer).
//
// Discretizations of the dynamics x' = f(x) + e7 u, f the nominal drift plus
// the planet-rotation terms, linearized about a reference (x^k, u^k):
//
//   trapezoid  the trapezoidal rule on the Jacobians and affine terms at the
//              nodes (5.49). The bank then follows the trapezoid of the rates,
//              which is not what the plant flies, and the state defect of the
//              nonlinear dynamics between nodes is not controlled.
//   exact      (optimizer.discretization: exact) the bank rate is held
//              constant on each interval, so the bank
//              is piecewise linear between the nodes, exactly what
//              plant::BankCommand interpolates and the actuator follows. From
//              each reference node the nonlinear dynamics are integrated over
//              the interval together with the state transition matrix Phi_i
//              and the rate sensitivity Gamma_i (variational equations
//              Phi' = J Phi, Gamma' = J Gamma + e7), and the constraint is
//              x_{i+1} = Phi_i x_i + Gamma_i u_i + c_i,
//              c_i = F(x^k_i, u^k_i) - Phi_i x^k_i - Gamma_i u^k_i, with F the
//              propagated node. At a converged iterate the defect
//              F(x_i, u_i) - x_{i+1} is that of the integrator. The rate u_N of
//              the last node enters no interval.
//
// The exact propagation is fixed-step classical RK4 with substeps of at most
// kExactSubstepMaxS. Integrating the variational equations in the same RK4
// stages gives the exact derivatives of the discrete RK4 map, so the linear
// model is consistent with the propagated defect to rounding. A fixed step
// keeps the work per interval constant and independent of the iterate (no
// step-size control to differentiate through, no allocation); docs/scp.md
// measures its agreement with the CVODE plant.

#include <cstddef>
#include <string>
#include <vector>

#include "core/models/entry_dynamics.h"
#include "core/solver/problem_builder.h"

namespace corridor::scp {

enum class Discretization { kTrapezoid, kExact };

// "trapezoid", "exact"; Parse throws InputError (field `field`) otherwise.
const char* ToString(Discretization discretization);
Discretization ParseDiscretization(const std::string& name, const std::string& source,
                                   const std::string& field);

// The largest RK4 substep of the exact discretization, in seconds.
inline constexpr double kExactSubstepMaxS = 1.0;

// Discretize() propagates the exact intervals in parallel (oneTBB, in the
// caller's task arena), at least this many to a task, so that the short
// horizons of the last online cycles stay on one thread.
inline constexpr std::size_t kExactIntervalsPerTask = 16;

// The number of equal RK4 substeps for an interval of `interval_s` seconds.
int ExactSubsteps(double interval_s);

// One interval of x' = f(x) + e7 u (rotation included, nominal environment)
// from x0 with the bank rate u held, over the dimensionless duration dt.
struct IntervalPropagation {
  models::Vector7 end;                                             // F(x0, u, dt)
  models::Matrix7 state_sensitivity = models::Matrix7::Zero();     // dF / dx0 (Phi)
  models::Vector7 rate_sensitivity = models::Vector7::Zero();      // dF / du (Gamma)
  models::Vector7 duration_sensitivity = models::Vector7::Zero();  // dF / d dt (Sigma)
};

// RK4 with `substeps` equal steps; the sensitivities only when
// `with_sensitivities` (otherwise left zero). The duration sensitivity is the
// free-final-time term of the time-dilation formulation (Szmuk and Acikmese
// 2018): with tau = t / dt on [0, 1] the interval solves dz/dtau = dt F(z), and
// Sigma' = F(z) + dt J Sigma is integrated in the same RK4 stages, so Sigma
// is the exact derivative of the discrete map with respect to dt (the substep
// count held).
IntervalPropagation PropagateInterval(const models::EntryModel& model, const models::Vector7& x0,
                                      double u, double dt, int substeps, bool with_sensitivities);

// The linear model of one interval:
//   to x_{i+1} = from x_i + rate_from u_i + rate_to u_{i+1} + affine.
// Exact: to = I, from = Phi_i, rate_from = Gamma_i, rate_to = 0.
// Exact only: duration = Sigma_i, the sensitivity of x_{i+1} to the step dt
// (zero for the trapezoid), used by a free final time (FreeDuration below).
struct IntervalDynamics {
  models::Matrix7 to = models::Matrix7::Identity();
  models::Matrix7 from = models::Matrix7::Identity();
  models::Vector7 rate_from = models::Vector7::Zero();
  models::Vector7 rate_to = models::Vector7::Zero();
  models::Vector7 affine = models::Vector7::Zero();
  models::Vector7 duration = models::Vector7::Zero();
};

struct DiscretizationOptions {
  Discretization kind = Discretization::kExact;
  // Trapezoid only: linearize the planet-rotation terms too (the tracking
  // law), or evaluate them on the reference and keep them in the affine term
  // (the optimizer, as in the seed). The exact discretization always
  // differentiates the full dynamics.
  bool linearize_rotation = false;
};

// The interval models about the reference (x, u) on a grid of step dt (the
// exact discretization with ExactSubsteps of the interval).
std::vector<IntervalDynamics> Discretize(const models::EntryModel& model,
                                         const std::vector<models::Vector7>& x,
                                         const std::vector<double>& u, double dt,
                                         const DiscretizationOptions& options);

// Whether every interval model and every path value and gradient is finite.
// A linearization about an iterate that has left the models' domain (an
// altitude where the density overflows, a speed of zero) is not, and a
// subproblem built from it would carry non-finite data: callers test this
// first and treat a false as a failed subproblem (a numerical outcome, not
// an API error).
bool LinearizationFinite(const std::vector<IntervalDynamics>& dynamics,
                         const std::vector<models::PathValues>& path);

// The nonlinear defects d_i (i < N) of a node trajectory: for the exact
// discretization F(x_i, u_i) - x_{i+1}; for the trapezoid
// x_i + dt/2 (f_i + f_{i+1}) - x_{i+1} (f_i including e7 u_i).
std::vector<models::Vector7> Defects(const models::EntryModel& model,
                                     const std::vector<models::Vector7>& x,
                                     const std::vector<double>& u, double dt,
                                     const DiscretizationOptions& options);

// The node variables (7 states and the bank rate of every node) of a
// subproblem, allocated on `builder` at construction: all states first, node
// by node, then all bank rates.
class NodeVariables {
 public:
  NodeVariables(socp::ProblemBuilder& builder, int nodes);
  int nodes() const { return nodes_; }
  int state(int i, int j) const { return first_ + 7 * i + j; }
  int bank_rate(int i) const { return first_ + 7 * nodes_ + i; }

 private:
  int first_ = 0;
  int nodes_ = 0;
};

// The virtual controls nu_i (7 per node) of the trust-region algorithm,
// allocated on `builder`; they relax interval i's dynamics by
// VirtualControlInjection.
class VirtualControls {
 public:
  VirtualControls(socp::ProblemBuilder& builder, int nodes);
  int control(int i, int j) const { return first_ + 7 * i + j; }

 private:
  int first_ = 0;
};

// What the virtual controls add to interval i's dynamics: dt/2 (nu_i +
// nu_{i+1}) for the trapezoid, dt nu_i for the exact discretization.
models::Vector7 VirtualControlInjection(Discretization kind, const std::vector<models::Vector7>& nu,
                                        int i, double dt);

// Measures the node variables from an offset trajectory: x_i = x[i] + z_i and
// u_i = u[i] + w_i. Empty vectors mean zero (absolute variables).
struct Offset {
  const std::vector<models::Vector7>* x = nullptr;
  const std::vector<double>* u = nullptr;
};

// A free final time in the dynamics rows: `variable` is the subproblem's
// total dimensionless flight time T (dt = T / N on N intervals) and
// `reference_dt` the step the interval models were linearized at. Interval i
// then reads x_{i+1} = Phi_i x_i + Gamma_i u_i + Sigma_i (T / N - reference_dt)
// + c_i. Exact discretization only.
struct FreeDuration {
  int variable = -1;
  double reference_dt = 0.0;
};

// Adds the N * 7 equality rows of the interval models `dynamics` (of kind
// `kind`: the exact rows omit the zero rate_to terms), relaxed by the virtual
// controls when given, with the free-duration term when `duration` is given
// (ApiError unless kind is kExact).
void AddDynamics(socp::ProblemBuilder& builder, const NodeVariables& nodes,
                 const std::vector<IntervalDynamics>& dynamics, Discretization kind, double dt,
                 const Offset& offset = {}, const VirtualControls* virtual_controls = nullptr,
                 const FreeDuration* duration = nullptr);

// Adds node i's three linearized path constraints, normalized by their limits,
//   p_c(x^k) / lim_c + grad p_c(x^k) / lim_c . (x_i - x^k) <= 1 (+ slack),
// with p the path values at the linearization point x^k; `slack` is a
// variable index or -1 for none.
void AddPathLimits(socp::ProblemBuilder& builder, const NodeVariables& nodes, int i,
                   const models::PathValues& path, const models::Vector7& linearization_point,
                   const double limits[3], int slack, const Offset& offset = {});

}  // namespace corridor::scp
