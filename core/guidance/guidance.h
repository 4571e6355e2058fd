#pragma once
// The interface between guidance laws and the Monte Carlo runner.
//
// A guidance law is a Guidance: shared, immutable after construction, it
// creates one TrialLaw per trial (Start), and the one trial loop (Fly, in
// trial_loop.cc) flies that trial: it owns the plant, the guidance cycles,
// the navigation error, the mission change, the terminal events, the
// evaluation, the lift-up bounds, the timing and the turning of exceptions
// into recorded trial failures. Each cycle the loop hands the TrialLaw the
// navigated state, the time and the target in force, and flies the bank
// command history it returns until the next cycle. Fly() is const and
// thread-safe: a campaign shares one Guidance between all worker threads
// (each trial builds its own plant and TrialLaw). Fly() never throws for
// numerical trouble: a solver or integrator failure is recorded in the
// outcome's status.
//
// The laws are registered by name in registry.cc (docs/plugins.md shows how
// to add one).

#include <array>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/mission/mission.h"
#include "core/plant/plant.h"

namespace corridor::guidance {

// A knowledge error on the six states (m, deg, deg, m/s, deg, deg), added to
// what guidance is told at each cycle; the plant flies the true state.
using StateError = std::array<double, 6>;

// A new target announced at a given time (Wang 2018, Table 6.2).
struct MissionChange {
  std::string name;
  double time_s = 0.0;
  mission::Target target;
};

struct TrialSetup {
  plant::FlightState initial_state;           // the dispersed entry state, as flown
  models::EnvironmentDispersion environment;  // the true environment the plant flies
  // The navigation error at guidance cycle k (empty: perfect knowledge).
  std::function<StateError(int cycle)> navigation_error;
  std::optional<MissionChange> mission_change;
};

// Outcome codes stored in /trials/status.
enum class TrialStatus : int {
  kOk = 0,
  kIntegratorFailure = 1,  // CVODE failed; the trajectory ends there
  kGuidanceFailure = 2,    // no usable guidance solution even after fallbacks
  kException = 3,          // an unexpected exception, message in failure_reason
  kFallback = 4,           // reserved: fallbacks are counted per cycle, not a trial failure
};
const char* ToString(TrialStatus status);

// One guidance cycle's record (stored under /cycles).
struct CycleRecord {
  int cycle = 0;
  double time_s = 0.0;
  double reference_solve_s = 0.0;  // SOCP reference update (online), 0 otherwise
  int reference_iterations = 0;
  std::string reference_status;   // solver status, or "" when not solved
  double tracking_solve_s = 0.0;  // tracking QCQP
  int tracking_iterations = 0;
  std::string tracking_status;
  bool fallback = false;  // guidance kept the last good command
  // The in-flight aerodynamic estimate the cycle's problems predicted with
  // (ClosedLoopSettings::aero_estimate_gain): lift and drag scale on the
  // guidance model, 1 when there is none.
  double lift_estimate = 1.0;
  double drag_estimate = 1.0;
};

// What full lift up (bank 0 from entry to the final time) achieves in a
// trial's own environment and from its own entry state. It is an indicator of
// what any guidance can do there, not a proof: full lift up keeps the first
// heat pulse close to the lowest peak any bank history reaches (how close on
// the nominal mission: docs/benchmark.md, "Heat-rate limit") and flies about
// the farthest downrange. A negative margin says the limit or the target is
// practically out of reach for this trial, whatever the guidance does.
struct LiftUpBounds {
  // 1 - peak heat rate / limit of the lift-up flight.
  double margin_heat_rate = std::numeric_limits<double>::quiet_NaN();
  // The lift-up flight's ground range from the entry point minus the target's
  // (great circles on the planet's radius), m.
  double range_margin_m = std::numeric_limits<double>::quiet_NaN();
};
LiftUpBounds FlyLiftUp(const mission::Mission& mission, const mission::Target& target,
                       const models::EntryModel& model, const TrialSetup& setup);

struct TrialOutcome {
  TrialStatus status = TrialStatus::kOk;
  std::string failure_reason;
  mission::FlightReport report;
  plant::Trajectory trajectory;
  std::vector<CycleRecord> cycles;
  int solver_calls = 0;
  int solver_failures = 0;
  double solver_time_max_s = 0.0;
  double solver_time_total_s = 0.0;
  double wall_time_s = 0.0;
  LiftUpBounds lift_up;  // NaN when the trial did not get that far
};

// What the trial loop gives a law at the start of guidance cycle k.
struct CycleInput {
  int cycle = 0;              // k, 0-based
  int cycles = 1;             // the number of cycles of the trial
  double time_s = 0.0;        // t_k, the cycle's start
  double end_time_s = 0.0;    // t_k+1 (the last cycle: the horizon's end)
  double final_time_s = 0.0;  // the horizon's end tf
  // The true state plus the cycle's navigation error; its bank_deg is the
  // actuator's own, known exactly.
  plant::FlightState navigated;
  mission::Target target;  // the target in force (after a mission change)
  // The aerodynamic accelerations the accelerometers sense at t_k: the true
  // state's lift and drag in the true (dispersed) environment, in g0.
  models::AeroAccelerations sensed_aero;
};

// The solver work of one cycle, summed into the trial's outcome.
struct SolverUse {
  int calls = 0;
  int failures = 0;  // net: a failure recovered within the cycle counts 0
  double time_total_s = 0.0;
  double time_max_s = 0.0;  // the longest single solve
  void AddSolve(double seconds);
};

// What a law returns for one cycle.
struct CycleOutput {
  // The bank command flown from t_k until the next cycle (the last cycle:
  // until the flight ends). A law that falls back returns its last good one.
  plant::BankCommand command;
  // The cycle's record for /cycles; laws without cycle records (open loop)
  // leave it empty.
  std::optional<CycleRecord> record;
  SolverUse solver;
};

// Thrown by a TrialLaw when it cannot produce a command (a plug-in that
// returned an error, for example). The trial loop stops the flight there and
// records the trial as a guidance failure with this message; any other
// exception is recorded as kException.
class LawFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The per-trial state of a law, created by Guidance::Start for one trial and
// used by one thread.
class TrialLaw {
 public:
  virtual ~TrialLaw() = default;
  virtual CycleOutput Cycle(const CycleInput& input) = 0;
};

// The cycles of a trial: `cycles` equal cycles over [t0, final_time_s].
struct CycleSchedule {
  int cycles = 1;
  double final_time_s = 0.0;
};

class Guidance {
 public:
  virtual ~Guidance() = default;
  // The law's registered name ("open-loop", "offline", "online", "plugin").
  virtual std::string Name() const = 0;
  // The cycles of the trial `setup`.
  virtual CycleSchedule Schedule(const TrialSetup& setup) const = 0;
  // A fresh per-trial law. May throw (recorded as the trial's failure).
  virtual std::unique_ptr<TrialLaw> Start(const TrialSetup& setup) const = 0;
  // False for laws that do not see a mission change: the trial is then
  // flown and evaluated against the mission's own target.
  virtual bool FollowsMissionChange() const { return true; }

  // The trial loop (trial_loop.cc): flies one trial under this law.
  TrialOutcome Fly(const TrialSetup& setup) const;

  const mission::Mission& mission() const { return mission_; }
  const models::EntryModel& model() const { return *model_; }

 protected:
  Guidance(const mission::Mission& mission, std::shared_ptr<const models::EntryModel> model);

 private:
  const mission::Mission& mission_;
  std::shared_ptr<const models::EntryModel> model_;
};

}  // namespace corridor::guidance
