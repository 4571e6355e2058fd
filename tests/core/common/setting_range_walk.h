#pragma once
// Walks a table of SettingRange entries (core/common/setting_range.h) and
// proves that a settings struct's Validate() and the parser of its block
// apply the same range to every entry: the default lies in the range (or is
// unset); each bound is accepted by both, and the parser sets the member to
// it; a value just outside each bound is refused by Validate() (ApiError)
// and by the parser (InputError naming the field), both messages naming the
// range.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <span>
#include <string>
#include <type_traits>

#include "core/common/error.h"
#include "core/common/setting_range.h"

namespace corridor::test {

// The value a member holds (the value of a set optional; nullopt when unset).
template <class T>
std::optional<T> HeldValue(const T& v) {
  return v;
}
template <class T>
std::optional<T> HeldValue(const std::optional<T>& v) {
  return v;
}

// The range as both messages print it.
template <class V>
std::string RangeText(V min, V max) {
  if constexpr (std::is_floating_point_v<V>) {
    return fmt::format("[{:g}, {:g}]", min, max);
  } else {
    return fmt::format("[{}, {}]", min, max);
  }
}

// `Root` is the struct whose Validate() is called and which the parser
// returns; `part(root)` is the struct the table's members belong to (root
// itself or a nested member). `parse(key, text)` parses a block holding only
// `key: text` and returns the Root; `field_prefix` + key is the field the
// parser's InputError must name.
template <class Root, class S, class M, class Part, class Parse>
void ExpectOneRangePerSetting(std::span<const SettingRange<S, M>> table, Part part, Parse parse,
                              const std::string& field_prefix) {
  using V = typename SettingRange<S, M>::Value;
  ASSERT_FALSE(table.empty());
  for (const SettingRange<S, M>& d : table) {
    SCOPED_TRACE(d.key);
    const std::string range = RangeText(d.min, d.max);
    Root defaults;
    EXPECT_NO_THROW(defaults.Validate());
    if (const std::optional<V> v = HeldValue(part(defaults).*d.member)) {
      EXPECT_GE(*v, d.min);
      EXPECT_LE(*v, d.max);
    }
    for (const V bound : {d.min, d.max}) {
      Root s;
      part(s).*d.member = bound;
      EXPECT_NO_THROW(s.Validate()) << bound;
      const Root parsed = parse(d.key, fmt::format("{}", bound));
      EXPECT_EQ(HeldValue(part(parsed).*d.member), std::optional<V>(bound));
    }
    V below{}, above{};
    if constexpr (std::is_floating_point_v<V>) {
      below = d.min - std::max(0.5 * std::abs(d.min), 1e-15);
      above = d.max + std::max(0.5 * std::abs(d.max), 1e-15);
    } else {
      below = d.min - 1;
      above = d.max + 1;
    }
    for (const V outside : {below, above}) {
      Root s;
      part(s).*d.member = outside;
      try {
        s.Validate();
        ADD_FAILURE() << "Validate() accepted " << outside;
      } catch (const ApiError& e) {
        EXPECT_NE(std::string(e.what()).find(d.key), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find(range), std::string::npos) << e.what();
      }
      try {
        parse(d.key, fmt::format("{}", outside));
        ADD_FAILURE() << "the parser accepted " << outside;
      } catch (const InputError& e) {
        EXPECT_EQ(e.field(), field_prefix + d.key) << e.what();
        EXPECT_NE(std::string(e.what()).find(range), std::string::npos) << e.what();
      }
    }
  }
}

}  // namespace corridor::test
