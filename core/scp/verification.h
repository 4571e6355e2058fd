#pragma once
// Verification of an optimized trajectory: its bank history flown through the
// CVODE plant with nominal models, so that the optimizer's prediction is
// never presented as the flight.

#include "core/mission/mission.h"
#include "core/scp/scp.h"

namespace corridor::scp {

// The node trajectory in user units (path values at the nodes, bank rate u).
plant::Trajectory ToTrajectory(const models::EntryModel& model, const NodeTrajectory& nodes);

// The piecewise-linear bank command through the nodes' bank angles. It is
// rate-feasible by construction (the trapezoidal bank update is bounded by
// the bank-rate limit), so the plant's actuator follows it exactly.
plant::BankCommand BankCommandOf(const NodeTrajectory& nodes, const models::Scaling& scaling);

struct Verification {
  mission::FlightReport optimized;   // the optimizer's own prediction at the nodes
  mission::FlightReport propagated;  // the plant's flight under the bank history
  plant::Trajectory propagated_trajectory;
};

// Flies the bank history of `result` from the mission's entry state to its
// final time (nominal environment, the mission's plant settings, no altitude
// stop other than the floor).
Verification Verify(const mission::Mission& mission, const models::EntryModel& model,
                    const ScpResult& result);

}  // namespace corridor::scp
