// The C++ plug-in shim's error convention: what a law or factory throws comes
// back as code 1 and a truncated, NUL-terminated message; success is 0.
#include "corridor/guidance_plugin.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <stdexcept>
#include <string>

namespace corridor::plugin {
namespace {

TEST(WriteMessage, TruncatesAndTerminates) {
  char buffer[6];
  std::memset(buffer, 'x', sizeof buffer);
  WriteMessage("heat rate exceeded", buffer, sizeof buffer);
  EXPECT_STREQ(buffer, "heat ");  // 5 characters and the NUL
  WriteMessage("ok", buffer, sizeof buffer);
  EXPECT_STREQ(buffer, "ok");
  char one[1] = {'x'};
  WriteMessage("anything", one, 1);
  EXPECT_EQ(one[0], '\0');
  WriteMessage("ignored", nullptr, 0);  // no buffer: nothing written, no crash
}

TEST(ReturnCodeOf, ZeroWhenTheBodyReturns) {
  char message[32] = "untouched";
  int runs = 0;
  EXPECT_EQ(ReturnCodeOf([&] { ++runs; }, message, sizeof message), 0);
  EXPECT_EQ(runs, 1);
  EXPECT_STREQ(message, "untouched");
}

TEST(ReturnCodeOf, OneAndTheMessageWhenTheBodyThrows) {
  char message[32] = {};
  EXPECT_EQ(ReturnCodeOf([] { throw std::runtime_error("bank command out of range"); }, message,
                         sizeof message),
            1);
  EXPECT_STREQ(message, "bank command out of range");
  char small[8] = {};
  EXPECT_EQ(ReturnCodeOf([] { throw std::invalid_argument("settings_json is not JSON"); }, small,
                         sizeof small),
            1);
  EXPECT_STREQ(small, "setting");
  EXPECT_EQ(ReturnCodeOf([] { throw 42; }, message, sizeof message), 1);
  EXPECT_STREQ(message, "an unknown exception");
}

}  // namespace
}  // namespace corridor::plugin
