#pragma once
// Private to core/scp: the unit conversions, constants and the infeasibility
// retry schedule that the fixed-time optimizer (scp.cc) and the
// free-final-time optimizer (free_time.cc) share.

#include "core/models/entry_dynamics.h"
#include "core/models/planet.h"
#include "core/scp/scp.h"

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

}  // namespace corridor::scp::detail
