// InputError's message: source, 1-based line when known, field when known,
// and what was expected, in that order.
#include "core/common/error.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace corridor {
namespace {

TEST(InputError, MessageNamesSourceLineFieldAndExpectation) {
  const InputError e("m.yaml", 12, "entry.altitude_m", "expected a number");
  EXPECT_STREQ(e.what(), "m.yaml:12: field 'entry.altitude_m': expected a number");
  EXPECT_EQ(e.source(), "m.yaml");
  EXPECT_EQ(e.line(), 12);
  EXPECT_EQ(e.field(), "entry.altitude_m");
}

TEST(InputError, UnknownLineAndFieldAreLeftOut) {
  EXPECT_STREQ(InputError("m.yaml", 0, "seed", "expected an integer").what(),
               "m.yaml: field 'seed': expected an integer");
  EXPECT_STREQ(InputError("command line", 0, "", "expected a store").what(),
               "command line: expected a store");
  EXPECT_STREQ(InputError("m.yaml", 3, "", "not a map").what(), "m.yaml:3: not a map");
}

// Bad input is a runtime_error (the user's), a misused API a logic_error
// (the programmer's); callers catch them apart.
TEST(ApiError, IsALogicErrorNotAnInputError) {
  try {
    throw ApiError("BankCommand: empty");
  } catch (const InputError&) {
    FAIL() << "caught as InputError";
  } catch (const std::logic_error& e) {
    EXPECT_STREQ(e.what(), "BankCommand: empty");
  }
  try {
    throw InputError("f", 1, "k", "x");
  } catch (const std::logic_error&) {
    FAIL() << "caught as logic_error";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "f:1: field 'k': x");
  }
}

}  // namespace
}  // namespace corridor
