#pragma once
// The interface between guidance laws and the Monte Carlo runner.
//
// A Guidance flies one dispersed trial end to end: it owns the closed loop
// (guidance cycles, the plant) and returns a TrialOutcome. Implementations are
// immutable after construction and Fly() is const and thread-safe: a campaign
// shares one instance between all worker threads (each call builds its own
// plant and solver workspaces). Fly() never throws for numerical trouble: a
// solver or integrator failure is recorded in the outcome's status.

#include <array>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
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
};

// What full lift up (bank 0 from entry to the final time) achieves in a
// trial's own environment and from its own entry state. It is an indicator of
// what any guidance can do there, not a proof: full lift up keeps the first
// heat pulse close to the lowest peak any bank history reaches (within about
// 0.1 % on the nominal mission, see the benchmark page) and flies about the
// farthest downrange. A negative margin says the limit or the target is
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

class Guidance {
 public:
  virtual ~Guidance() = default;
  // "open-loop", "offline" or "online".
  virtual std::string Name() const = 0;
  virtual TrialOutcome Fly(const TrialSetup& setup) const = 0;
};

// Open loop: a fixed bank command (a constant, or a reference's bank history)
// flown without feedback.
class OpenLoopGuidance final : public Guidance {
 public:
  OpenLoopGuidance(const mission::Mission& mission, std::shared_ptr<const models::EntryModel> model,
                   plant::BankCommand command);
  std::string Name() const override { return "open-loop"; }
  TrialOutcome Fly(const TrialSetup& setup) const override;

 private:
  const mission::Mission& mission_;
  std::shared_ptr<const models::EntryModel> model_;
  plant::BankCommand command_;
};

}  // namespace corridor::guidance
