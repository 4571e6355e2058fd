#pragma once
// The truth plant: SUNDIALS CVODE integrating the 3-DOF entry dynamics
// (Eqs. 5.1-5.6, planet rotation included) in the dispersed environment, with
// the bank angle driven through a rate-limited actuator.
//
// Integrated state (dimensionless time t / sqrt(R0/g0)):
//   [r, theta, phi, V, gamma, psi, sigma, Q]
// where sigma is the actuator's bank angle and Q the heat load in MJ/m^2
// (integral of the heat rate), integrated as a quadrature so that it is as
// accurate as the trajectory.
//
// Actuator: sigma' = clamp(sigma_c'(t) + (sigma_c(t) - sigma) / tau, -rmax, rmax).
// A rate-feasible piecewise-linear command is followed exactly (the
// feed-forward term carries its slope); a step or an infeasible slope is
// slewed at the rate limit, then settles with time constant tau.
//
// Stop events are located by CVODE's root finding: the final time (a stop
// time), an altitude floor, optionally a target altitude crossed downward and
// optionally a terminal condition (altitude, speed or specific energy crossed
// downward; see TerminalCondition), the end of a free-final-time flight. Peaks of heat rate,
// dynamic pressure and normal load are located the same way, as roots of their time derivatives, so
// they are exact to the integration tolerance rather than to the output grid.
//
// A CVODE failure is a status with CVODE's message, never an exception. A
// Plant is not thread-safe; use one per thread (each owns its CVODE memory).

#include <memory>
#include <optional>
#include <string>

#include "core/models/entry_dynamics.h"
#include "core/plant/bank_command.h"
#include "core/plant/trajectory.h"

namespace corridor::plant {

enum class IntegrationMethod { kAdams, kBdf };

// The quantity whose downward crossing ends a free-final-time flight.
enum class TerminalQuantity { kNone, kAltitude, kSpeed, kEnergy };

// "none", "altitude", "speed", "energy".
const char* ToString(TerminalQuantity q);

// A terminal condition: the flight ends when `quantity` first descends
// through `level`, in the quantity's unit: altitude in m, speed (Earth-
// relative) in m/s, specific energy in J/kg. The specific energy is
//   E = V^2 / 2 + g0 R0 (1 - R0 / r),
// the kinetic energy per unit mass plus the inverse-square potential measured
// from the reference sphere (zero at rest on it); see SpecificEnergy_J_kg.
struct TerminalCondition {
  TerminalQuantity quantity = TerminalQuantity::kNone;
  double level = 0.0;
  bool active() const { return quantity != TerminalQuantity::kNone; }
};

// The specific energy (J/kg) of a state of the plant, as TerminalCondition
// defines it.
double SpecificEnergy_J_kg(const models::Scaling& scaling, const FlightState& state);

struct PlantOptions {
  IntegrationMethod method = IntegrationMethod::kBdf;
  double relative_tolerance = 1e-10;
  double absolute_tolerance = 1e-10;  // on the dimensionless states
  // The most internal CVODE steps per CVODE call, i.e. between two stored
  // samples (an output interval, cut short by command breakpoints and
  // events); not a budget for a whole Advance().
  long max_steps = 200000;
  double max_step_s = 0.0;                  // 0: no limit
  double output_step_s = 1.0;               // spacing of the stored samples
  double altitude_floor_m = 0.0;            // the flight stops when it descends through this
  std::optional<double> target_altitude_m;  // stop when descending through it, if set
  TerminalCondition terminal;               // stop when met (none by default)
  double bank_rate_limit_deg_s = 10.0;
  double actuator_time_constant_s = 0.5;

  // Throws ApiError naming the first invalid option and its valid range
  // (the ranges are declared once in core/plant/settings_ranges.h).
  void Validate() const;
};

// How a flight ended. kFinalTime: the end time of the final Advance was
// reached (with a terminal condition set, this is its safeguard, the
// mission's max_time_s). kTerminalAltitude/Speed/Energy: the terminal
// condition was met. The integer values are stored in campaign stores
// (/trials/termination_code, docs/file-formats.md) and must not change.
enum class Termination {
  kRunning = 0,
  kFinalTime = 1,
  kAltitudeFloor = 2,
  kTargetAltitude = 3,
  kFailed = 4,
  kTerminalAltitude = 5,
  kTerminalSpeed = 6,
  kTerminalEnergy = 7,
};
const char* ToString(Termination t);

struct Peak {
  double value = 0.0;
  double time_s = 0.0;
};

struct FlightSummary {
  Termination termination = Termination::kRunning;
  std::string message;  // the integrator's message when termination == kFailed
  FlightState final_state;
  Peak heat_rate_W_m2;
  Peak dynamic_pressure_Pa;
  Peak normal_load_g;
  double heat_load_J_m2 = 0.0;
  long steps = 0;
  long rhs_evaluations = 0;
  bool ok() const { return termination != Termination::kFailed; }
};

class Plant {
 public:
  Plant(const models::EntryModel& model, const models::EnvironmentDispersion& environment,
        const PlantOptions& options);
  ~Plant();
  Plant(const Plant&) = delete;
  Plant& operator=(const Plant&) = delete;

  // Starts a flight at `initial` (its bank_deg is the actuator's initial bank).
  // Clears the stored trajectory and peaks.
  void Start(const FlightState& initial);

  // Integrates from the current time to `end_time_s` under `command`, or until
  // a stop event, storing samples on the output grid. Returns kRunning when
  // `end_time_s` was reached and `is_final` is false (the flight can be
  // advanced again, for example by the next guidance cycle); kFinalTime when
  // it was reached and `is_final` is true; kAltitudeFloor, kTargetAltitude or
  // kTerminal* at a stop event; kFailed when CVODE fails (see Summary().message). Once
  // finished, further calls return the termination and do nothing.
  Termination Advance(double end_time_s, const BankCommand& command, bool is_final = false);

  // The current state in user units; the actuator's bank and bank rate.
  FlightState state() const;
  double bank_rate_deg_s() const;
  bool finished() const { return termination_ != Termination::kRunning; }
  const Trajectory& trajectory() const { return trajectory_; }
  FlightSummary Summary() const;
  const models::EntryModel& model() const { return model_; }
  const models::EnvironmentDispersion& environment() const { return env_; }

  // CVODE's right-hand side and root functions (public for the C callbacks).
  struct Impl;

 private:
  const models::EntryModel& model_;
  models::EnvironmentDispersion env_;
  PlantOptions options_;
  std::unique_ptr<Impl> impl_;
  Trajectory trajectory_;
  Termination termination_ = Termination::kRunning;
  std::string message_;
  Peak peak_heat_, peak_q_, peak_load_;
  double next_output_time_s_ = 0.0;
};

// Flies from `initial` under `command` until `final_time_s` or a stop event,
// and returns the summary; the trajectory is copied to `trajectory` if given.
FlightSummary Fly(const models::EntryModel& model, const models::EnvironmentDispersion& environment,
                  const PlantOptions& options, const FlightState& initial,
                  const BankCommand& command, double final_time_s,
                  Trajectory* trajectory = nullptr);

}  // namespace corridor::plant
