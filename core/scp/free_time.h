#pragma once
// Free final time in the trajectory optimizer (issue 18), after the
// time-dilation formulation of free-final-time SCvx (Szmuk and Acikmese
// 2018). The grid keeps N equal intervals, fixed in the dilated time
// tau = (t - t0) / T on [0, 1]; the flight time T = tf - t0 is a decision
// variable of every subproblem. The exact discretization propagates each
// interval's state, state transition matrix, bank-rate sensitivity and
// duration sensitivity Sigma_i = d x_{i+1} / d dt together
// (core/scp/transcription.h), and the dynamics rows read
//   x_{i+1} = Phi_i x_i + Gamma_i u_i + Sigma_i (T / N - T^k / N) + c_i.
//
// The iteration is Algorithm 5.1 (the basic algorithm of core/scp/scp.h):
// the componentwise trust region on the states, plus |T - T^k| <= the time
// trust region, the bounds T in [min, max] from the mission, the terminal
// continuation, the proximal term (with the time step in it) and the
// infeasibility retries (the trust regions widened 2x up to 16x, then the
// continuation reach halved down to 1/16), each switched by its ScpSettings
// key as in the fixed-time optimizer; export_directory receives every
// subproblem as CBF under the fixed-time optimizer's file names. Step
// acceleration is not implemented: its default is off here, and asking for
// it is an API error. It converges when the exact terminal conditions hold, every state
// changed by less than its tolerance and T by less than the time tolerance.
//
// Objectives: those of ScpSettings::objective (the final speed, or the heat
// load, whose integral now depends on T to first order through the step),
// plus time_weight times the flight time in seconds when time_weight != 0
// (negative rewards a longer flight).
//
// Exceptions for API errors (invalid settings, a trapezoid discretization,
// an algorithm other than basic, elastic subproblems, step acceleration, a
// guessed flight time outside the bounds); the numerical outcome is the ScpResult's status.

#include "core/mission/mission.h"
#include "core/scp/scp.h"

namespace corridor::scp {

struct FreeTimeSettings {
  double min_flight_time_s = 1200.0;  // bounds of T = tf - t0, seconds; min <= max
  double max_flight_time_s = 2000.0;
  double trust_region_s = 100.0;  // |T - T^k| <= this (times the widening), > 0
  double tolerance_s = 0.5;       // convergence: |T - T^k| <= this, > 0
  // Added to the subproblem objective per second of flight time, in the
  // objective's dimensionless unit (the final speed in units of sqrt(g0 R0),
  // or the heat load in 1e3 seed units); 0 (default) leaves tf to the
  // objective. Range [-1, 1].
  double time_weight = 0.0;
  // Whether the trajectory stays above the interface before its end. A
  // flight that ends at the interface altitude ends at its first crossing,
  // so a trajectory that dips below the interface and climbs back, or rides
  // along it, is cut short by the plant's terminal event
  // (docs/free-final-time.md). When on, every node before the last stays at
  // or above the target altitude, and every node earlier than
  // interface_clearance_lead_s before the end stays interface_clearance_m
  // above it, so that the flight between nodes cannot graze the interface.
  // Default on; Validate() names the valid ranges of the two margins.
  bool stay_above_interface = true;
  double interface_clearance_m = 1000.0;
  double interface_clearance_lead_s = 60.0;

  // Throws ApiError naming the first invalid setting and its valid range.
  void Validate() const;
};

// The bounds of a free-final-time mission, measured from its entry time.
// ApiError unless mission.free_final_time().
FreeTimeSettings FreeTimeSettingsFromMission(const mission::Mission& mission);

// Optimizes over the flight time as well. problem.final_time_s is the initial
// guess of tf; the result's trajectory has N + 1 equal steps to the optimal tf
// (its time_s.back()). `initial_guess`, when given, must have N + 1 nodes on
// [t0, problem.final_time_s].
ScpResult OptimizeFreeFinalTime(const models::EntryModel& model, const ScpProblem& problem,
                                const ScpSettings& settings, const FreeTimeSettings& free_time,
                                const NodeTrajectory* initial_guess = nullptr);

// The mission's optimum: OptimizeFreeFinalTime for a free-final-time mission,
// Optimize otherwise.
ScpResult OptimizeMission(const mission::Mission& mission, const models::EntryModel& model,
                          const ScpSettings& settings);

}  // namespace corridor::scp
