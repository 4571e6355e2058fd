// The one trial loop that flies every guidance law (see guidance.h).
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <exception>
#include <utility>

#include "core/guidance/guidance.h"

namespace corridor::guidance {

void SolverUse::AddSolve(double seconds) {
  ++calls;
  time_total_s += seconds;
  time_max_s = std::max(time_max_s, seconds);
}

Guidance::Guidance(const mission::Mission& mission, std::shared_ptr<const models::EntryModel> model)
    : mission_(mission), model_(std::move(model)) {}

namespace {

// The true state plus the cycle's knowledge error (the bank is the
// actuator's own, known exactly).
plant::FlightState Navigated(const plant::FlightState& truth, const StateError& e) {
  plant::FlightState n = truth;
  n.altitude_m += e[0];
  n.longitude_deg += e[1];
  n.latitude_deg += e[2];
  n.speed_m_s += e[3];
  n.flight_path_deg += e[4];
  n.heading_deg += e[5];
  return n;
}

// True when the flight ended at the mission's terminal event (free final
// time, issue 18): a normal end, even before the last guidance cycle.
bool EndedAtTerminalEvent(const plant::FlightSummary& s) {
  return s.termination == plant::Termination::kTerminalAltitude ||
         s.termination == plant::Termination::kTerminalSpeed ||
         s.termination == plant::Termination::kTerminalEnergy;
}

}  // namespace

TrialOutcome Guidance::Fly(const TrialSetup& setup) const {
  const auto start = std::chrono::steady_clock::now();
  TrialOutcome out;
  mission::Mission flown_mission = mission_;  // its target may change in flight
  try {
    const models::EntryModel& model = *model_;
    plant::Plant plant(model, setup.environment, mission_.plant);
    plant.Start(setup.initial_state);
    const CycleSchedule schedule = Schedule(setup);
    std::unique_ptr<TrialLaw> law = Start(setup);
    const double t0 = setup.initial_state.time_s;
    const double tf = schedule.final_time_s;
    const double cycle_s = (tf - t0) / schedule.cycles;
    const bool retargets = setup.mission_change && FollowsMissionChange();
    bool changed = false;
    int flown = 0;  // cycles flown
    std::optional<std::string> law_failure;
    for (int k = 0; k < schedule.cycles; ++k) {
      const double tk = t0 + k * cycle_s;
      const double tk1 = k + 1 == schedule.cycles ? tf : t0 + (k + 1) * cycle_s;
      if (retargets && !changed && tk >= setup.mission_change->time_s - 1e-9) {
        flown_mission.target = setup.mission_change->target;
        changed = true;
      }
      CycleInput in;
      in.cycle = k;
      in.cycles = schedule.cycles;
      in.time_s = tk;
      in.end_time_s = tk1;
      in.final_time_s = tf;
      in.navigated = Navigated(plant.state(),
                               setup.navigation_error ? setup.navigation_error(k) : StateError{});
      in.target = flown_mission.target;
      {
        const models::Vector7 truth = plant.state().ToScaled(model.scaling());
        in.sensed_aero = model.Aero(truth[models::kR], truth[models::kV], setup.environment);
      }
      CycleOutput cycle;
      try {
        cycle = law->Cycle(in);
      } catch (const LawFailure& e) {
        law_failure = fmt::format("guidance cycle {} at t = {:.1f} s: {}", k, tk, e.what());
        break;
      }
      out.solver_calls += cycle.solver.calls;
      out.solver_failures += cycle.solver.failures;
      out.solver_time_total_s += cycle.solver.time_total_s;
      out.solver_time_max_s = std::max(out.solver_time_max_s, cycle.solver.time_max_s);
      if (cycle.record) out.cycles.push_back(std::move(*cycle.record));
      ++flown;
      // The last cycle flies on to the plant's end time: the horizon's end
      // or, with a terminal event, its safeguard (the event ends it first).
      const bool last = k + 1 == schedule.cycles;
      const plant::Termination term =
          plant.Advance(last ? std::max(tk1, mission_.PlantEndTime_s()) : tk1, cycle.command, last);
      if (term == plant::Termination::kFailed) break;
      if (plant.finished()) break;
    }
    const plant::FlightSummary summary = plant.Summary();
    out.report = mission::Evaluate(flown_mission, summary);
    out.trajectory = plant.trajectory();
    out.lift_up = FlyLiftUp(mission_, flown_mission.target, model, setup);
    // A completed flight is a trial outcome even when some cycles fell back
    // to the last good command: the fallbacks are counted in solver_failures
    // and flagged per cycle, and the flight's margins speak for themselves.
    if (law_failure) {
      out.status = TrialStatus::kGuidanceFailure;
      out.failure_reason = *law_failure;
    } else if (!summary.ok()) {
      out.status = TrialStatus::kIntegratorFailure;
      out.failure_reason = summary.message;
    } else if (flown < schedule.cycles) {
      if (summary.termination != plant::Termination::kFinalTime && !EndedAtTerminalEvent(summary)) {
        out.status = TrialStatus::kGuidanceFailure;
        out.failure_reason =
            fmt::format("the flight ended early ({}) at t = {:.1f} s",
                        plant::ToString(summary.termination), summary.final_state.time_s);
      }
    }
    // A flight whose every cycle fell back was never guided: not ok.
    if (out.status == TrialStatus::kOk && !out.cycles.empty() &&
        std::all_of(out.cycles.begin(), out.cycles.end(),
                    [](const CycleRecord& c) { return c.fallback; })) {
      out.status = TrialStatus::kGuidanceFailure;
      out.failure_reason =
          fmt::format("every one of the {} guidance cycles fell back (no usable guidance solution)",
                      out.cycles.size());
    }
  } catch (const LawFailure& e) {  // the law refused to start the trial
    out.status = TrialStatus::kGuidanceFailure;
    out.failure_reason = e.what();
  } catch (const std::exception& e) {
    out.status = TrialStatus::kException;
    out.failure_reason = e.what();
  }
  out.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace corridor::guidance
