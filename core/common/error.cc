#include "core/common/error.h"

#include <fmt/format.h>

namespace corridor {
namespace {

std::string FormatInputError(const std::string& source, int line, const std::string& field,
                             const std::string& what_expected) {
  std::string where = source;
  if (line > 0) where += fmt::format(":{}", line);
  if (field.empty()) return fmt::format("{}: {}", where, what_expected);
  return fmt::format("{}: field '{}': {}", where, field, what_expected);
}

}  // namespace

InputError::InputError(std::string source, int line, std::string field,
                       const std::string& what_expected)
    : std::runtime_error(FormatInputError(source, line, field, what_expected)),
      source_(std::move(source)),
      line_(line),
      field_(std::move(field)) {}

}  // namespace corridor
