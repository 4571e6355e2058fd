#pragma once
// A mission file: the vehicle, planet and atmosphere, the entry state, the
// target, the flight time, the limits and the plant's integration settings.
// See docs/file-formats.md ("Mission files") for the schema; configs/missions/ holds the
// shipped examples.

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/common/config_node.h"
#include "core/models/entry_dynamics.h"
#include "core/plant/plant.h"

namespace corridor::mission {

// The five terminal conditions (altitude, longitude, latitude, flight-path
// angle, heading). The final speed has no condition: the optimizer's
// objective decides it.
struct Target {
  double altitude_m = 25000.0;
  double longitude_deg = 12.0;
  double latitude_deg = 70.0;
  double flight_path_deg = -10.0;
  double heading_deg = 90.0;
};

struct Limits {
  double heat_rate_W_m2 = 1.52e6;
  double dynamic_pressure_Pa = 18000.0;
  double normal_load_g = 2.5;
  double bank_max_deg = 80.0;
  double bank_rate_max_deg_s = 10.0;
  std::optional<double> bank_acceleration_max_deg_s2;
};

// Free final time (issue 18). The flight time of a free-final-time mission
// is a decision of the optimizer within [min_s, max_s]; guess_s is its
// initial value (and Mission::flight_time_s). Schema: docs/file-formats.md,
// "Free final time".
struct FlightTimeBounds {
  double min_s = 0.0;
  double max_s = 0.0;
  double guess_s = 0.0;
};

// The terminal event that ends a flight of the plant, with the latest time
// it may end at (the safeguard when the condition is never met).
struct Terminal {
  plant::TerminalCondition condition;
  double max_time_s = 0.0;
};

struct Mission {
  std::string name;
  std::string source;  // the file it was read from
  std::string text;    // the file's text, stored with results for provenance
  // The text of every data file (CSV table) the mission names, by the name
  // it gives the file (`table: ../vehicles/rlv/cl.csv`). Stored with results
  // beside `text`, so that a store rebuilds the mission without the files.
  std::map<std::string, std::string> data_files;
  models::EntryModelConfig model;
  // With `heat_rate: {model: sutton-graves}`, the planet constant k (the
  // heat-rate coefficient is then k / sqrt(vehicle.nose_radius_m)).
  std::optional<double> sutton_graves_constant;
  bool heat_rate_power_law = false;  // `heat_rate: {model: power-law}` was given
  plant::FlightState entry;
  Target target;
  double flight_time_s = 1600.0;  // fixed case: the flight time; free case: the guess
  std::optional<FlightTimeBounds> flight_time_bounds;  // set for a free final time
  std::optional<Terminal> terminal;                    // set: flights end at its event
  Limits limits;
  plant::PlantOptions plant;

  bool free_final_time() const { return flight_time_bounds.has_value(); }
  // The end time given to the plant: the terminal event's max_time_s when a
  // terminal condition is set (the flight normally ends earlier, at the
  // event), otherwise flight_time_s.
  double PlantEndTime_s() const { return terminal ? terminal->max_time_s : flight_time_s; }
};

// Reads and validates a mission file. Throws InputError naming the file, the
// line and the field for unknown keys, missing fields, wrong types and
// out-of-range values. The file's `optimizer:` and `guidance:` blocks must be
// mappings; their contents are the settings of the components above
// core/mission, which setup::MissionFile (core/setup/mission_file.h) parses.
Mission LoadMission(const std::string& path);
// Parses a mission's text (`root` is its YAML). The data files it names are
// read from disk relative to root.source(), unless `stored_files` is given:
// then they are read only from those copies (Mission::data_files of the
// mission as first read), and a name without a copy is an InputError.
Mission ParseMission(const ConfigNode& root, const std::string& text,
                     const std::map<std::string, std::string>* stored_files = nullptr);

// Dispersible mission quantities: the numeric parts of a mission a campaign
// may disperse by dotted path (docs/file-formats.md, "Dispersing mission
// quantities"). Which paths exist depends on the mission's form: the table
// scale factors only with aero tables, vehicle.nose_radius_m and
// heat_rate.planet_constant only with Sutton-Graves heating,
// heat_rate_coefficient only without a heat_rate block.
struct QuantityInfo {
  std::string path;
  double nominal = 0.0;
  bool positive = false;  // a dispersed value must stay > 0
};
std::vector<QuantityInfo> DispersibleQuantities(const Mission& mission);
// The quantity at `path`, or nullopt when it is not dispersible.
std::optional<QuantityInfo> FindQuantity(const Mission& mission, const std::string& path);
// Why `path` cannot be dispersed, for an error message: no such key in the
// mission file, not a number, or a number that is not dispersible, followed
// by the list of the dispersible paths.
std::string WhyNotDispersible(const Mission& mission, const std::string& path);
// Sets the quantity at a dispersible `path` to `value` (ApiError otherwise)
// and re-derives what depends on it (the heat-rate coefficient from a nose
// radius or a Sutton-Graves constant).
void SetQuantity(Mission& mission, const std::string& path, double value);

// How a mission whose quantities were changed from `nominal` flies: its entry
// state, and the multipliers on CL, CD, the heat-rate coefficient and the
// actuator time constant that make the nominal models fly it. They are exact:
// mass and reference area enter the 3-DOF dynamics and the normal load only
// through Aref / m, the table scales and the heat-rate coefficient are factors.
struct TrueVehicle {
  plant::FlightState entry;
  double lift_multiplier = 1.0;
  double drag_multiplier = 1.0;
  double heat_rate_multiplier = 1.0;
  double actuator_time_constant_multiplier = 1.0;
};
TrueVehicle CompareToNominal(const Mission& nominal, const Mission& truth);

// Great-circle distance (m) on the reference sphere between two points given
// by longitude and latitude in degrees.
double GreatCircleDistance_m(double radius_m, double lon1_deg, double lat1_deg, double lon2_deg,
                             double lat2_deg);

// Summary of one flown trajectory against the mission: the final state, the
// peaks and heat load, the miss distance and the margins (1 - peak/limit;
// negative means violated) of the three path constraints.
struct FlightReport {
  plant::FlightSummary flight;
  double miss_distance_m = 0.0;   // ground distance from the target
  double altitude_error_m = 0.0;  // final minus target
  double flight_path_error_deg = 0.0;
  double heading_error_deg = 0.0;  // wrapped to (-180, 180]
  double margin_heat_rate = 0.0;
  double margin_dynamic_pressure = 0.0;
  double margin_normal_load = 0.0;
};
FlightReport Evaluate(const Mission& mission, const plant::FlightSummary& flight);

}  // namespace corridor::mission
