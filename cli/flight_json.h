#pragma once
// JSON and text renderings of one flight, in the contract's shape.

#include <nlohmann/json.hpp>
#include <string>

#include "core/mission/mission.h"

namespace corridor::cli {

// A state as the contract's `final` object (time, altitude, longitude,
// latitude, speed, flight-path and heading angles, bank).
nlohmann::json StateJson(const plant::FlightState& state);

// The contract's flight summary: final state, peaks, heat load, miss distance
// (plus termination, peak times, margins and terminal errors).
nlohmann::json FlightJson(const mission::Mission& mission, const mission::FlightReport& report);

// A short human-readable summary for the terminal.
std::string FlightText(const mission::Mission& mission, const mission::FlightReport& report);

}  // namespace corridor::cli
