#pragma once
// A sampled trajectory in SI units and degrees: the columns of the contract's
// HDF5 trajectory group, one vector per column, all of equal length.

#include <array>
#include <string>
#include <vector>

#include "core/models/entry_dynamics.h"

namespace corridor::plant {

// A state in user units.
struct FlightState {
  double time_s = 0.0;
  double altitude_m = 0.0;
  double longitude_deg = 0.0;
  double latitude_deg = 0.0;
  double speed_m_s = 0.0;
  double flight_path_deg = 0.0;
  double heading_deg = 0.0;
  double bank_deg = 0.0;

  // The dimensionless 7-state of the optimizer model (time is not included).
  models::Vector7 ToScaled(const models::Scaling& scaling) const;
  static FlightState FromScaled(const models::Vector7& x, double time_s,
                                const models::Scaling& scaling);
};

struct Trajectory {
  std::vector<double> time_s;
  std::vector<double> altitude_m;
  std::vector<double> longitude_deg;
  std::vector<double> latitude_deg;
  std::vector<double> speed_m_s;
  std::vector<double> flight_path_deg;
  std::vector<double> heading_deg;
  std::vector<double> bank_deg;
  std::vector<double> bank_rate_deg_s;
  std::vector<double> heat_rate_W_m2;
  std::vector<double> dynamic_pressure_Pa;
  std::vector<double> normal_load_g;

  std::size_t size() const { return time_s.size(); }
  void Reserve(std::size_t n);
  void Clear();
  // Appends one sample: the state, the bank rate and path values at it.
  void Append(const FlightState& state, double bank_rate_deg_s, const models::PathValues& path);
  FlightState StateAt(std::size_t i) const;

  struct Column {
    const char* name;
    const char* units;
    const std::vector<double>* values;
  };
  // The twelve columns in contract order, with their units.
  std::vector<Column> Columns() const;
  // The same twelve vectors, mutable, in the same order.
  std::array<std::vector<double>*, 12> ColumnData();
};

}  // namespace corridor::plant
