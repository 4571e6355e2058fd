#include "core/guidance/guidance.h"

#include <chrono>
#include <exception>

namespace corridor::guidance {

const char* ToString(TrialStatus status) {
  switch (status) {
    case TrialStatus::kOk:
      return "ok";
    case TrialStatus::kIntegratorFailure:
      return "integrator_failure";
    case TrialStatus::kGuidanceFailure:
      return "guidance_failure";
    case TrialStatus::kException:
      return "exception";
    case TrialStatus::kFallback:
      return "fallback";
  }
  return "unknown";
}

OpenLoopGuidance::OpenLoopGuidance(const mission::Mission& mission,
                                   std::shared_ptr<const models::EntryModel> model,
                                   plant::BankCommand command)
    : mission_(mission), model_(std::move(model)), command_(std::move(command)) {}

TrialOutcome OpenLoopGuidance::Fly(const TrialSetup& setup) const {
  const auto start = std::chrono::steady_clock::now();
  TrialOutcome out;
  try {
    const plant::FlightSummary flight =
        plant::Fly(*model_, setup.environment, mission_.plant, setup.initial_state, command_,
                   mission_.flight_time_s, &out.trajectory);
    out.report = mission::Evaluate(mission_, flight);
    if (!flight.ok()) {
      out.status = TrialStatus::kIntegratorFailure;
      out.failure_reason = flight.message;
    }
  } catch (const std::exception& e) {
    out.status = TrialStatus::kException;
    out.failure_reason = e.what();
  }
  out.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace corridor::guidance
