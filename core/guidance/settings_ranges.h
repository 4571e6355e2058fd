#pragma once
// The range of each numeric setting of a mission's `guidance:` block,
// declared once: ClosedLoopSettings::Validate(), TrackingSettings::Validate()
// and ParseClosedLoopSettings() all check these tables, and the tests walk
// them. Each member's initializer in closed_loop.h or tracking.h is its
// default; an optional member is unset by default.

#include <optional>
#include <span>

#include "core/common/setting_range.h"
#include "core/guidance/closed_loop.h"
#include "core/guidance/tracking.h"

namespace corridor::guidance {

// ClosedLoopSettings: cycles, intervals_per_cycle, recovery_iterations,
// reference_elastic_weight, reference_proximal_weight (keys of `guidance:`).
using ClosedLoopIntegerSetting = SettingRange<ClosedLoopSettings, int>;
using ClosedLoopRealSetting = SettingRange<ClosedLoopSettings, double>;
using ClosedLoopOptionalSetting = SettingRange<ClosedLoopSettings, std::optional<double>>;
std::span<const ClosedLoopIntegerSetting> ClosedLoopIntegerSettings();
std::span<const ClosedLoopRealSetting> ClosedLoopRealSettings();
std::span<const ClosedLoopOptionalSetting> ClosedLoopOptionalSettings();

// TrackingSettings: the weights and bank-error bound (keys of `guidance:`)
// and the path margins (keys of `guidance.path_margin`).
using TrackingRealSetting = SettingRange<TrackingSettings, double>;
using TrackingOptionalSetting = SettingRange<TrackingSettings, std::optional<double>>;
using PathMarginSetting = SettingRange<TrackingSettings::PathMargin, double>;
std::span<const TrackingRealSetting> TrackingRealSettings();
std::span<const TrackingOptionalSetting> TrackingOptionalSettings();
std::span<const PathMarginSetting> PathMarginSettings();

// The closed range of every entry of TrackingSettings::error_tolerance
// (keys of `guidance.error_tolerance`: altitude_m ... bank_deg).
inline constexpr double kErrorToleranceMin = 1e-9;
inline constexpr double kErrorToleranceMax = 1e9;

}  // namespace corridor::guidance
