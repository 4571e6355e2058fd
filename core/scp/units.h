#pragma once
// Private to core/scp: the unit conversions, constants, node bounds,
// solve accounting, the infeasibility retry schedule and the subproblem export
// that the fixed-time optimizer (scp.cc) and the free-final-time optimizer
// (free_time.cc) share.

#include <fmt/format.h>

#include <string>
#include <vector>

#include "core/models/entry_dynamics.h"
#include "core/models/planet.h"
#include "core/scp/scp.h"
#include "core/scp/transcription.h"
#include "core/solver/cbf.h"
#include "core/solver/problem_builder.h"
#include "core/solver/socp.h"

namespace corridor::scp::detail {

// Scale of the heat-load objective inside the SOCP: thousands of seed units
// (kW/m^2 over dimensionless time), so that the objective is O(1) like the
// dimensionless speed objectives.
inline constexpr double kHeatObjectiveScale = 1e-3;

// The states with a terminal condition, in the order of mission::Target.
inline constexpr int kTerminalStates[5] = {models::kR, models::kTheta, models::kPhi, models::kGamma,
                                           models::kPsi};

// User-unit vector (m, deg, ..., m/s, ...) to dimensionless per-state values.
inline models::Vector7 ToScaledPerState(const StateVectorSi& si, const models::Scaling& s) {
  models::Vector7 v;
  v << si[0] / s.length_m(), si[1] * models::kDegToRad, si[2] * models::kDegToRad,
      si[3] / s.speed_m_s(), si[4] * models::kDegToRad, si[5] * models::kDegToRad,
      si[6] * models::kDegToRad;
  return v;
}

// The inverse of ToScaledPerState.
inline StateVectorSi ToSiPerState(const models::Vector7& v, const models::Scaling& s) {
  return {v[0] * s.length_m(),     v[1] * models::kRadToDeg, v[2] * models::kRadToDeg,
          v[3] * s.speed_m_s(),    v[4] * models::kRadToDeg, v[5] * models::kRadToDeg,
          v[6] * models::kRadToDeg};
}

// The box bounds of every node in the SOCP's dimensionless units: the bank
// angle and bank rate within the mission's limits, and the state bounds
// (5.43) on r, V and gamma from the settings.
struct NodeBounds {
  double sigma_max = 0.0;
  double rate_max = 0.0;
  double r_min = 0.0, r_max = 0.0;
  double v_min = 0.0, v_max = 0.0;
  double gamma_min = 0.0, gamma_max = 0.0;
};

inline NodeBounds NodeBoundsOf(const ScpProblem& problem, const ScpSettings& settings,
                               const models::Scaling& s) {
  NodeBounds n;
  n.sigma_max = problem.limits.bank_max_deg * models::kDegToRad;
  n.rate_max = problem.limits.bank_rate_max_deg_s * models::kDegToRad * s.time_s();
  n.r_min = s.RadiusFromAltitude(settings.altitude_min_m);
  n.r_max = s.RadiusFromAltitude(settings.altitude_max_m);
  n.v_min = s.SpeedToScaled(settings.speed_min_m_s);
  n.v_max = s.SpeedToScaled(settings.speed_max_m_s);
  n.gamma_min = settings.flight_path_min_deg * models::kDegToRad;
  n.gamma_max = settings.flight_path_max_deg * models::kDegToRad;
  return n;
}

// Adds the orthant row coefficient * x_column <= rhs.
inline void AddBound(socp::ProblemBuilder& b, int column, double coefficient, double rhs) {
  socp::AffineExpression e(-rhs);
  e.Add(column, coefficient);
  b.AddInequality(e);
}

// Adds node i's rows |sigma_i| <= sigma_max, |u_i| <= rate_max and
// r_min <= r_i <= r_max, in this order.
inline void AddBankAndRadiusBounds(socp::ProblemBuilder& b, const NodeVariables& v, int i,
                                   const NodeBounds& n) {
  AddBound(b, v.state(i, models::kSigma), 1.0, n.sigma_max);
  AddBound(b, v.state(i, models::kSigma), -1.0, n.sigma_max);
  AddBound(b, v.bank_rate(i), 1.0, n.rate_max);
  AddBound(b, v.bank_rate(i), -1.0, n.rate_max);
  AddBound(b, v.state(i, models::kR), 1.0, n.r_max);
  AddBound(b, v.state(i, models::kR), -1.0, -n.r_min);
}

// Adds node i's rows v_min <= V_i <= v_max and gamma_min <= gamma_i <=
// gamma_max, in this order.
inline void AddSpeedAndFlightPathBounds(socp::ProblemBuilder& b, const NodeVariables& v, int i,
                                        const NodeBounds& n) {
  AddBound(b, v.state(i, models::kV), 1.0, n.v_max);
  AddBound(b, v.state(i, models::kV), -1.0, -n.v_min);
  AddBound(b, v.state(i, models::kGamma), 1.0, n.gamma_max);
  AddBound(b, v.state(i, models::kGamma), -1.0, -n.gamma_min);
}

// Counts one subproblem solve in the run's totals and in the iteration's
// record, and returns whether the solver found the subproblem primal
// infeasible (what the retry schedule below responds to).
inline bool RecordSolve(const socp::Result& sol, ScpResult& result, IterationRecord& rec) {
  ++result.socp_solves;
  result.solver_time_s += sol.solve_time_s + sol.setup_time_s;
  rec.solver_iterations += sol.iterations;
  rec.solver_time_s += sol.solve_time_s + sol.setup_time_s;
  return sol.status == socp::Status::kPrimalInfeasible ||
         sol.status == socp::Status::kPrimalInfeasibleInaccurate;
}

// Writes subproblem `problem` of iteration `k` as CBF into `directory`
// (which must exist): iteration_<k>.cbf for the first attempt (widening and
// reach scale both 1), iteration_<k>_widened_<w>_reach_<r>.cbf for a retry.
inline void ExportSubproblem(const socp::Problem& problem, const std::string& directory, int k,
                             double widening, double reach_scale) {
  socp::WriteCbfFile(socp::FromProblem(problem),
                     widening == 1.0 && reach_scale == 1.0
                         ? fmt::format("{}/iteration_{:03d}.cbf", directory, k)
                         : fmt::format("{}/iteration_{:03d}_widened_{:g}_reach_{:g}.cbf", directory,
                                       k, widening, reach_scale));
}

// The schedule of an infeasible subproblem's retries: the trust region is
// widened (doubled, up to 16 times its size), then reset while the terminal
// conditions' reach is halved (down to 1/16). Advances `widening` and
// `reach_scale` (both start at 1) to the next retry and returns true, or
// returns false when the schedule is exhausted.
inline bool NextInfeasibilityRetry(double& widening, double& reach_scale) {
  if (widening < 16.0 && reach_scale == 1.0) {
    widening *= 2.0;
  } else if (reach_scale > 1.0 / 16.0) {
    widening = 1.0;
    reach_scale *= 0.5;
  } else {
    return false;
  }
  return true;
}

// Adds, for every node i < nodes, the cone
//   ||(p_i - 1, 2 (x_i - x_i^k) ./ scale)|| <= p_i + 1,
// that is ||(x_i - x_i^k) ./ scale||^2 <= p_i, with x_i^k = reference[i] and
// p_i the variable first + i (the line search's step s_i, scale 1).
inline void AddSquaredDistanceCones(socp::ProblemBuilder& b, const NodeVariables& v,
                                    const std::vector<models::Vector7>& reference,
                                    const models::Vector7& scale, int first, int nodes) {
  auto entry = [](double constant, int column, double coefficient) {
    socp::AffineExpression e(constant);
    e.Add(column, coefficient);
    return e;
  };
  for (int i = 0; i < nodes; ++i) {
    const models::Vector7& xk = reference[static_cast<std::size_t>(i)];
    std::vector<socp::AffineExpression> cone{entry(1.0, first + i, 1.0),
                                             entry(-1.0, first + i, 1.0)};
    for (int j = 0; j < 7; ++j)
      cone.push_back(entry(-2.0 * xk[j] / scale[j], v.state(i, j), 2.0 / scale[j]));
    b.AddSecondOrderCone(cone);
  }
}

// Adds, for every node i < nodes, weight * ||(x_i - x_i^k) ./ scale||^2 to
// the objective as seven squared terms (ProblemBuilder::AddSquaredTerm: the
// solver's quadratic diagonal, no cone and no epigraph variable), with
// x_i^k = reference[i]: the proximal term of the basic algorithm, scale its
// trust region. The terms are added whatever the weight, zero included, so
// that the problem's quadratic diagonal has the same size every iteration.
inline void AddSquaredDistanceTerms(socp::ProblemBuilder& b, const NodeVariables& v,
                                    const std::vector<models::Vector7>& reference,
                                    const models::Vector7& scale, double weight, int nodes) {
  for (int i = 0; i < nodes; ++i) {
    const models::Vector7& xk = reference[static_cast<std::size_t>(i)];
    for (int j = 0; j < 7; ++j) {
      socp::AffineExpression e(-xk[j] / scale[j]);
      e.Add(v.state(i, j), 1.0 / scale[j]);
      b.AddSquaredTerm(e, weight);
    }
  }
}

}  // namespace corridor::scp::detail
