#pragma once
// Verification of an optimized trajectory: its bank history flown through the
// CVODE plant with nominal models, so that the optimizer's prediction is
// never presented as the flight.

#include "core/mission/mission.h"
#include "core/scp/scp.h"

namespace corridor::scp {

// The node trajectory in user units (path values at the nodes, bank rate u).
plant::Trajectory ToTrajectory(const models::EntryModel& model, const NodeTrajectory& nodes);

// The piecewise-linear bank command through the nodes' bank angles. Under the
// exact discretization it is the bank the optimizer planned (its rate held on
// each interval); under the trapezoid each slope is the mean of two node
// rates. Either way every slope is within the bank-rate limit the nodes'
// rates obey, so the plant's actuator follows the command exactly.
plant::BankCommand BankCommandOf(const NodeTrajectory& nodes);

// The largest excess of each path limit on a flown trajectory's samples, as
// a fraction of the limit (max_t p(t) / p_max - 1, 0 when held throughout).
// The optimizer imposes the limits at its nodes only; on the plant's 1 s
// output this shows what happens between them.
struct PathExcess {
  double heat_rate = 0.0;
  double dynamic_pressure = 0.0;
  double normal_load = 0.0;
};
PathExcess LargestExcess(const plant::Trajectory& trajectory, const mission::Limits& limits);

struct Verification {
  mission::FlightReport optimized;   // the optimizer's own prediction at the nodes
  mission::FlightReport propagated;  // the plant's flight under the bank history
  plant::Trajectory propagated_trajectory;
  // Of the optimizer's nodes and of the plant's samples (mission.plant's
  // output step).
  PathExcess node_excess;
  PathExcess flown_excess;
};

// Flies the bank history of `result` from the mission's entry state to
// mission.PlantEndTime_s() in the nominal environment with the mission's
// plant settings, whose stop events (the altitude floor, a plant
// target_altitude_m, the terminal condition) end the flight early when met.
Verification Verify(const mission::Mission& mission, const models::EntryModel& model,
                    const ScpResult& result);

}  // namespace corridor::scp
