#pragma once
// The range of each numeric ScpSettings field, declared once: Validate() and
// ParseScpSettings() both check these tables, and the tests read them.

#include <span>

#include "core/scp/scp.h"

namespace corridor::scp {

// A numeric setting: its key in a mission's `optimizer:` block, the member it
// sets (whose initializer in ScpSettings is its default) and its closed
// range [min, max].
struct ScpRealSetting {
  const char* key;
  double ScpSettings::*member;
  double min;
  double max;
};
struct ScpIntegerSetting {
  const char* key;
  int ScpSettings::*member;
  int min;
  int max;
};

std::span<const ScpRealSetting> ScpRealSettings();
std::span<const ScpIntegerSetting> ScpIntegerSettings();

// The closed range of every entry of trust_region, initial_trust_region and
// tolerance (entries altitude_m ... bank_deg).
inline constexpr double kPerStateSettingMin = 1e-9;
inline constexpr double kPerStateSettingMax = 1e9;

}  // namespace corridor::scp
