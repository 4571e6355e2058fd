#include "core/guidance/guidance.h"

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

LiftUpBounds FlyLiftUp(const mission::Mission& mission, const mission::Target& target,
                       const models::EntryModel& model, const TrialSetup& setup) {
  const plant::FlightSummary flight =
      plant::Fly(model, setup.environment, mission.plant, setup.initial_state,
                 plant::BankCommand::Constant(0.0), mission.PlantEndTime_s(), nullptr);
  LiftUpBounds b;
  if (!flight.ok()) return b;
  const double radius_m = mission.model.planet.radius_m;
  const plant::FlightState& entry = setup.initial_state;
  const plant::FlightState& end = flight.final_state;
  b.margin_heat_rate = 1.0 - flight.heat_rate_W_m2.value / mission.limits.heat_rate_W_m2;
  b.range_margin_m =
      mission::GreatCircleDistance_m(radius_m, entry.longitude_deg, entry.latitude_deg,
                                     end.longitude_deg, end.latitude_deg) -
      mission::GreatCircleDistance_m(radius_m, entry.longitude_deg, entry.latitude_deg,
                                     target.longitude_deg, target.latitude_deg);
  return b;
}

}  // namespace corridor::guidance
