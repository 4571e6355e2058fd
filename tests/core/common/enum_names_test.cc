// An enum's name table: both directions of the conversion read the one table,
// and a name outside it is an InputError listing the names in table order.
#include "core/common/enum_names.h"

#include <gtest/gtest.h>

#include <string>

#include "core/common/error.h"

namespace corridor {
namespace {

enum class Colour { kRed, kGreen, kBlue, kUnnamed };

constexpr EnumName<Colour> kColours[] = {
    {Colour::kRed, "red"}, {Colour::kGreen, "green"}, {Colour::kBlue, "blue"}};
constexpr EnumName<Colour> kOne[] = {{Colour::kRed, "red"}};
constexpr EnumName<Colour> kTwo[] = {{Colour::kRed, "red"}, {Colour::kBlue, "blue"}};

TEST(EnumNames, NameAndValueAreInverse) {
  for (const EnumName<Colour>& e : kColours) {
    EXPECT_STREQ(NameIn(kColours, e.value), e.name);
    EXPECT_EQ(ValueNamedIn(kColours, e.name, "f.yaml", "colour"), e.value);
  }
  EXPECT_STREQ(NameIn(kColours, Colour::kUnnamed), "unknown");
}

TEST(EnumNames, ListReadsAsEnglish) {
  EXPECT_EQ(NameListOf(kOne), "red");
  EXPECT_EQ(NameListOf(kTwo), "red or blue");
  EXPECT_EQ(NameListOf(kColours), "red, green or blue");
}

TEST(EnumNames, UnknownNameIsAnInputErrorNamingTheField) {
  try {
    ValueNamedIn(kColours, "Red", "f.yaml", "paint.colour");  // names are case-sensitive
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "f.yaml");
    EXPECT_EQ(e.field(), "paint.colour");
    EXPECT_NE(std::string(e.what()).find("expected red, green or blue, found 'Red'"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace corridor
