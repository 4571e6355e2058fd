#pragma once
// An enum's names in files and on the command line, declared once as a table
// from which both directions of the conversion follow.

#include <cstddef>
#include <string>

#include "core/common/error.h"

namespace corridor {

// One value of an enum and its name.
template <typename Enum>
struct EnumName {
  Enum value;
  const char* name;
};

// The name of `value` in `table`, or "unknown" when the table lacks it.
template <typename Enum, std::size_t N>
const char* NameIn(const EnumName<Enum> (&table)[N], Enum value) {
  for (const EnumName<Enum>& e : table) {
    if (e.value == value) return e.name;
  }
  return "unknown";
}

// The table's names in its order for a message: "a", "a or b", "a, b or c".
template <typename Enum, std::size_t N>
std::string NameListOf(const EnumName<Enum> (&table)[N]) {
  std::string list;
  for (std::size_t i = 0; i < N; ++i) {
    if (i > 0) list += i + 1 == N ? " or " : ", ";
    list += table[i].name;
  }
  return list;
}

// The value that `name` names in `table`. Any other name throws
// InputError(source, 0, field, "expected <NameListOf(table)>, found '<name>'").
template <typename Enum, std::size_t N>
Enum ValueNamedIn(const EnumName<Enum> (&table)[N], const std::string& name,
                  const std::string& source, const std::string& field) {
  for (const EnumName<Enum>& e : table) {
    if (name == e.name) return e.value;
  }
  throw InputError(source, 0, field, "expected " + NameListOf(table) + ", found '" + name + "'");
}

}  // namespace corridor
