#pragma once
// The range of each numeric PlantOptions field, declared once:
// PlantOptions::Validate() and the parser of a mission's `plant:` block
// (core/mission/mission.cc) both check these tables, and the tests walk them.
// Each member's initializer in plant.h is its default (bank_rate_limit_deg_s
// defaults to the mission's limits.bank_rate_max_deg_s in a mission file);
// target_altitude_m is unset by default.

#include <optional>
#include <span>

#include "core/common/setting_range.h"
#include "core/plant/plant.h"

namespace corridor::plant {

using PlantRealSetting = SettingRange<PlantOptions, double>;
using PlantIntegerSetting = SettingRange<PlantOptions, long>;
using PlantOptionalSetting = SettingRange<PlantOptions, std::optional<double>>;
std::span<const PlantRealSetting> PlantRealSettings();
std::span<const PlantIntegerSetting> PlantIntegerSettings();
std::span<const PlantOptionalSetting> PlantOptionalSettings();

}  // namespace corridor::plant
