#include "cli/flight_json.h"

#include <fmt/format.h>

namespace corridor::cli {

nlohmann::json StateJson(const plant::FlightState& f) {
  return {{"time_s", f.time_s},
          {"altitude_m", f.altitude_m},
          {"longitude_deg", f.longitude_deg},
          {"latitude_deg", f.latitude_deg},
          {"speed_m_s", f.speed_m_s},
          {"flight_path_deg", f.flight_path_deg},
          {"heading_deg", f.heading_deg},
          {"bank_deg", f.bank_deg}};
}

nlohmann::json FlightJson(const mission::Mission& mission, const mission::FlightReport& r) {
  using nlohmann::json;
  const plant::FlightState& f = r.flight.final_state;
  const double seed_time_unit_s =
      mission.model.planet.radius_m > 0 ? models::Scaling(mission.model.planet).time_s() : 1.0;
  json j;
  j["status"] = plant::ToString(r.flight.termination);
  if (!r.flight.message.empty()) j["message"] = r.flight.message;
  j["final"] = StateJson(f);
  j["peaks"] = {{"heat_rate_W_m2", r.flight.heat_rate_W_m2.value},
                {"dynamic_pressure_Pa", r.flight.dynamic_pressure_Pa.value},
                {"normal_load_g", r.flight.normal_load_g.value}};
  j["peak_times_s"] = {{"heat_rate", r.flight.heat_rate_W_m2.time_s},
                       {"dynamic_pressure", r.flight.dynamic_pressure_Pa.time_s},
                       {"normal_load", r.flight.normal_load_g.time_s}};
  j["heat_load_J_m2"] = r.flight.heat_load_J_m2;
  // The seed's printed unit: integral of kW/m^2 over dimensionless time.
  j["heat_load_seed_units"] = r.flight.heat_load_J_m2 / 1e3 / seed_time_unit_s;
  j["miss_distance_m"] = r.miss_distance_m;
  j["terminal_errors"] = {{"altitude_m", r.altitude_error_m},
                          {"flight_path_deg", r.flight_path_error_deg},
                          {"heading_deg", r.heading_error_deg}};
  j["margins"] = {{"heat_rate", r.margin_heat_rate},
                  {"dynamic_pressure", r.margin_dynamic_pressure},
                  {"normal_load", r.margin_normal_load}};
  j["integrator"] = {{"steps", r.flight.steps}, {"rhs_evaluations", r.flight.rhs_evaluations}};
  return j;
}

std::string FlightText(const mission::Mission& mission, const mission::FlightReport& r) {
  const plant::FlightState& f = r.flight.final_state;
  std::string s;
  s += fmt::format("termination      {}\n", plant::ToString(r.flight.termination));
  if (!r.flight.message.empty()) s += fmt::format("message          {}\n", r.flight.message);
  s += fmt::format("final time       {:.3f} s\n", f.time_s);
  s += fmt::format("final altitude   {:.1f} m (target {:.1f} m)\n", f.altitude_m,
                   mission.target.altitude_m);
  s += fmt::format("final lon/lat    {:.4f} / {:.4f} deg (target {:.4f} / {:.4f})\n",
                   f.longitude_deg, f.latitude_deg, mission.target.longitude_deg,
                   mission.target.latitude_deg);
  s += fmt::format("final speed      {:.2f} m/s\n", f.speed_m_s);
  s += fmt::format("final gamma/psi  {:.4f} / {:.4f} deg\n", f.flight_path_deg, f.heading_deg);
  s += fmt::format("miss distance    {:.1f} m\n", r.miss_distance_m);
  s += fmt::format("peak heat rate   {:.2f} kW/m^2 at {:.1f} s (limit {:.1f}, margin {:+.4f})\n",
                   r.flight.heat_rate_W_m2.value / 1e3, r.flight.heat_rate_W_m2.time_s,
                   mission.limits.heat_rate_W_m2 / 1e3, r.margin_heat_rate);
  s += fmt::format("peak dyn. press. {:.1f} Pa at {:.1f} s (limit {:.1f}, margin {:+.4f})\n",
                   r.flight.dynamic_pressure_Pa.value, r.flight.dynamic_pressure_Pa.time_s,
                   mission.limits.dynamic_pressure_Pa, r.margin_dynamic_pressure);
  s += fmt::format("peak normal load {:.4f} g at {:.1f} s (limit {:.2f}, margin {:+.4f})\n",
                   r.flight.normal_load_g.value, r.flight.normal_load_g.time_s,
                   mission.limits.normal_load_g, r.margin_normal_load);
  s += fmt::format("heat load        {:.6e} J/m^2\n", r.flight.heat_load_J_m2);
  return s;
}

}  // namespace corridor::cli
