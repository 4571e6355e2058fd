#pragma once
// Mission changes: a new target announced in flight (Wang 2018, Table 6.2).

#include <optional>
#include <string>

#include "core/guidance/guidance.h"

namespace corridor::guidance {

// Table 6.2, applied to `base` (fields not named keep the base target):
//   case1  480 s  theta_f = 14 deg, phi_f = 69 deg
//   case2  480 s  h_f = 24 km, theta_f = 10 deg
//   case3  720 s  h_f = 24 km, phi_f = 69 deg
//   case4  720 s  theta_f = 10 deg, phi_f = 71 deg
// Returns nullopt for an unknown name.
std::optional<MissionChange> NamedMissionChange(const std::string& name,
                                                const mission::Target& base);

// A mission change from YAML: {name, time_s, target: {altitude_m, longitude_deg,
// latitude_deg, flight_path_deg, heading_deg}} where target fields default to
// `base`. Throws InputError with file, line and field.
MissionChange ParseMissionChange(const ConfigNode& node, const mission::Mission& mission);

// Reads a file whose top level is `mission_change:`.
MissionChange LoadMissionChange(const std::string& path, const mission::Mission& mission);

}  // namespace corridor::guidance
