#include "core/plant/trajectory.h"

namespace corridor::plant {

using models::kDegToRad;
using models::kRadToDeg;

models::Vector7 FlightState::ToScaled(const models::Scaling& s) const {
  models::Vector7 x;
  x << s.RadiusFromAltitude(altitude_m), longitude_deg * kDegToRad, latitude_deg * kDegToRad,
      s.SpeedToScaled(speed_m_s), flight_path_deg * kDegToRad, heading_deg * kDegToRad,
      bank_deg * kDegToRad;
  return x;
}

FlightState FlightState::FromScaled(const models::Vector7& x, double time_s,
                                    const models::Scaling& s) {
  FlightState f;
  f.time_s = time_s;
  f.altitude_m = s.AltitudeFromRadius(x[models::kR]);
  f.longitude_deg = x[models::kTheta] * kRadToDeg;
  f.latitude_deg = x[models::kPhi] * kRadToDeg;
  f.speed_m_s = s.SpeedToSi(x[models::kV]);
  f.flight_path_deg = x[models::kGamma] * kRadToDeg;
  f.heading_deg = x[models::kPsi] * kRadToDeg;
  f.bank_deg = x[models::kSigma] * kRadToDeg;
  return f;
}

void Trajectory::Reserve(std::size_t n) {
  for (std::vector<double>* v : ColumnData()) v->reserve(n);
}

void Trajectory::Clear() {
  for (std::vector<double>* v : ColumnData()) v->clear();
}

void Trajectory::Append(const FlightState& s, double bank_rate, const models::PathValues& path) {
  time_s.push_back(s.time_s);
  altitude_m.push_back(s.altitude_m);
  longitude_deg.push_back(s.longitude_deg);
  latitude_deg.push_back(s.latitude_deg);
  speed_m_s.push_back(s.speed_m_s);
  flight_path_deg.push_back(s.flight_path_deg);
  heading_deg.push_back(s.heading_deg);
  bank_deg.push_back(s.bank_deg);
  bank_rate_deg_s.push_back(bank_rate);
  heat_rate_W_m2.push_back(path.heat_rate_W_m2);
  dynamic_pressure_Pa.push_back(path.dynamic_pressure_Pa);
  normal_load_g.push_back(path.normal_load_g);
}

FlightState Trajectory::StateAt(std::size_t i) const {
  FlightState s;
  s.time_s = time_s.at(i);
  s.altitude_m = altitude_m.at(i);
  s.longitude_deg = longitude_deg.at(i);
  s.latitude_deg = latitude_deg.at(i);
  s.speed_m_s = speed_m_s.at(i);
  s.flight_path_deg = flight_path_deg.at(i);
  s.heading_deg = heading_deg.at(i);
  s.bank_deg = bank_deg.at(i);
  return s;
}

std::array<std::vector<double>*, 12> Trajectory::ColumnData() {
  return {&time_s,          &altitude_m,      &longitude_deg,       &latitude_deg,
          &speed_m_s,       &flight_path_deg, &heading_deg,         &bank_deg,
          &bank_rate_deg_s, &heat_rate_W_m2,  &dynamic_pressure_Pa, &normal_load_g};
}

std::vector<Trajectory::Column> Trajectory::Columns() const {
  return {{"time_s", "s", &time_s},
          {"altitude_m", "m", &altitude_m},
          {"longitude_deg", "deg", &longitude_deg},
          {"latitude_deg", "deg", &latitude_deg},
          {"speed_m_s", "m/s", &speed_m_s},
          {"flight_path_deg", "deg", &flight_path_deg},
          {"heading_deg", "deg", &heading_deg},
          {"bank_deg", "deg", &bank_deg},
          {"bank_rate_deg_s", "deg/s", &bank_rate_deg_s},
          {"heat_rate_W_m2", "W/m^2", &heat_rate_W_m2},
          {"dynamic_pressure_Pa", "Pa", &dynamic_pressure_Pa},
          {"normal_load_g", "g", &normal_load_g}};
}

}  // namespace corridor::plant
