#pragma once
// A numeric setting declared once: its key in the mission-file block it is
// read from, the member of the settings struct it sets (whose initializer is
// its default) and its closed range [min, max]. A settings struct's
// Validate() and the parser of its block both check one table of these, so
// the two cannot disagree (core/guidance/settings_ranges.h,
// core/plant/settings_ranges.h; core/scp/settings_ranges.h has its own).

#include <fmt/format.h>

#include <optional>
#include <string>
#include <type_traits>

#include "core/common/config_node.h"
#include "core/common/error.h"

namespace corridor {

// The value type of a member: T for T and for std::optional<T>.
template <class Member>
struct SettingValue {
  using type = Member;
};
template <class T>
struct SettingValue<std::optional<T>> {
  using type = T;
};

// One setting of `Settings` held in a member of type `Member` (a number, or
// an optional number that is unset by default and checked only when set).
template <class Settings, class Member>
struct SettingRange {
  using Value = typename SettingValue<Member>::type;
  const char* key;
  Member Settings::*member;
  Value min;
  Value max;

  // Whether `v` lies in [min, max] (NaN does not).
  bool Holds(Value v) const { return v >= min && v <= max; }
  // "<key> must be in [<min>, <max>], got <v>" (numbers as the parser's
  // messages print them).
  std::string Violation(Value v) const {
    if constexpr (std::is_floating_point_v<Value>) {
      return fmt::format("{} must be in [{:g}, {:g}], got {:g}", key, min, max, v);
    } else {
      return fmt::format("{} must be in [{}, {}], got {}", key, min, max, v);
    }
  }
};

// Throws ApiError "<owner>: <key> must be in [min, max], got v" when the
// member of `settings` is set and lies outside the range of `d`; `prefix` is
// put before the key (for a nested struct, "path_margin.").
template <class Settings, class Member>
void CheckSetting(const char* owner, const Settings& settings,
                  const SettingRange<Settings, Member>& d, const char* prefix = "") {
  const Member& m = settings.*d.member;
  if constexpr (std::is_same_v<Member,
                               std::optional<typename SettingRange<Settings, Member>::Value>>) {
    if (m && !d.Holds(*m)) throw ApiError(fmt::format("{}: {}{}", owner, prefix, d.Violation(*m)));
  } else {
    if (!d.Holds(m)) throw ApiError(fmt::format("{}: {}{}", owner, prefix, d.Violation(m)));
  }
}

// Sets the member of `settings` from `node`'s key `d.key` when present (an
// InputError naming the field and the range when the value lies outside it);
// an absent key keeps the member as it is.
template <class Settings, class Member>
void ReadSetting(const ConfigNode& node, const SettingRange<Settings, Member>& d,
                 Settings& settings) {
  using Value = typename SettingRange<Settings, Member>::Value;
  if (!node.Has(d.key)) return;
  if constexpr (std::is_floating_point_v<Value>) {
    settings.*d.member = node.GetDoubleIn(d.key, d.min, d.max);
  } else {
    settings.*d.member = static_cast<Value>(node.GetIntIn(d.key, d.min, d.max));
  }
}

}  // namespace corridor
