// Regression tests of the strict YAML reading every command relies on (issue
// 17, item 9): quoted numbers, non-decimal integers and empty or `~` values
// of optional keys are errors naming the file, line and field, never a
// silently different value.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "core/common/config_node.h"
#include "core/common/error.h"
#include "tests/cli/cli_test_util.h"

namespace corridor {
namespace {

namespace fs = std::filesystem;

// The InputError message of `get` on the document `yaml`, or "" when it
// does not throw.
template <typename Get>
std::string ErrorOf(const std::string& yaml, Get&& get) {
  try {
    get(ConfigNode::LoadString(yaml, "f.yaml"));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ConfigReader, AQuotedNumberIsNotANumber) {
  const std::string what = ErrorOf("guidance:\n  bank_deg: \"40\"\n", [](const ConfigNode& n) {
    return n.Child("guidance").GetDouble("bank_deg");
  });
  EXPECT_NE(what.find("f.yaml:2: field 'guidance.bank_deg'"), std::string::npos) << what;
  EXPECT_NE(what.find("quoted"), std::string::npos) << what;
  EXPECT_NE(ErrorOf("n: '8'\n", [](const ConfigNode& n) { return n.GetInt("n"); }), "");
  EXPECT_NE(ErrorOf("b: 'true'\n", [](const ConfigNode& n) { return n.GetBool("b"); }), "");
  // Unquoted, the same values read as before, and a quoted string is a string.
  EXPECT_EQ(ConfigNode::LoadString("x: 40\n", "f").GetDouble("x"), 40.0);
  EXPECT_EQ(ConfigNode::LoadString("x: -1.5e3\n", "f").GetDouble("x"), -1500.0);
  EXPECT_EQ(ConfigNode::LoadString("x: .5\n", "f").GetDouble("x"), 0.5);
  EXPECT_EQ(ConfigNode::LoadString("x: 8\n", "f").GetInt("x"), 8);
  EXPECT_EQ(ConfigNode::LoadString("x: \"40\"\n", "f").GetString("x"), "40");
}

TEST(ConfigReader, IntegersAndNumbersAreDecimal) {
  for (const char* text : {"trials: 0x8\n", "trials: 0o10\n", "trials: 1e3\n", "trials: 8.0\n"}) {
    const std::string what = ErrorOf(text, [](const ConfigNode& n) { return n.GetInt("trials"); });
    EXPECT_NE(what.find("field 'trials'"), std::string::npos) << text << what;
  }
  for (const char* text : {"x: 0x8\n", "x: .inf\n", "x: .nan\n", "x: 1,5\n"}) {
    EXPECT_NE(ErrorOf(text, [](const ConfigNode& n) { return n.GetDouble("x"); }), "") << text;
  }
}

TEST(ConfigReader, AnEmptyOptionalValueIsNotTheDefault) {
  for (const char* text : {"x: ~\n", "x:\n", "x: null\n"}) {
    const std::string what =
        ErrorOf(text, [](const ConfigNode& n) { return n.GetDouble("x", 1.0); });
    EXPECT_NE(what.find("field 'x'"), std::string::npos) << text << what;
    EXPECT_NE(ErrorOf(text, [](const ConfigNode& n) { return n.GetInt("x", 1); }), "") << text;
    EXPECT_NE(ErrorOf(text, [](const ConfigNode& n) { return n.GetString("x", "d"); }), "") << text;
    EXPECT_NE(ErrorOf(text, [](const ConfigNode& n) { return n.GetBool("x", true); }), "") << text;
  }
  // An absent key still takes the default.
  EXPECT_EQ(ConfigNode::LoadString("y: 2\n", "f").GetDouble("x", 1.0), 1.0);
}

// Found by scripts/fuzz: a complex key escaped as a yaml-cpp exception.
TEST(ConfigReader, AKeyThatIsAMappingIsBadInput) {
  const std::string what = ErrorOf("? {a: 1}\n: 2\nb: 3\n", [](const ConfigNode& n) {
    n.ExpectOnly({"b"});
    return 0;
  });
  EXPECT_NE(what.find("f.yaml:1"), std::string::npos) << what;
  EXPECT_NE(what.find("plain key"), std::string::npos) << what;
  EXPECT_NE(ErrorOf("? [x]\n: 2\n", [](const ConfigNode& n) { return n.Keys().size(); }), "");
}

TEST(ConfigReader, ADirectoryIsNotAFile) {
  cli::test::ScratchDir dir;
  try {
    ConfigNode::LoadFile(dir.path().string());
    FAIL() << "a directory was read as a YAML file";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("directory"), std::string::npos) << e.what();
  }
}

// The same rules reach the commands: a campaign with `trials: 0x8` and a
// mission with a quoted number are exit 2 naming the field.
TEST(ConfigReader, CommandsRejectTheSameValues) {
  cli::test::ScratchDir dir;
  const std::string mission = dir.File("m.yaml");
  const std::string text = cli::test::ReadText(cli::test::MissionPath());
  cli::test::WriteText(mission, text);
  cli::test::WriteText(dir.File("c.yaml"),
                       "mission: m.yaml\nguidance: {mode: open-loop, bank_deg: \"40\"}\n"
                       "trials: 8\nseed: 7\ndispersions: {}\nretention: all\n");
  cli::test::ExpectBadInput(
      cli::test::RunCorridor({"run", dir.File("c.yaml"), "--out", dir.File("s.h5")}),
      {"c.yaml:2", "guidance.bank_deg", "quoted"});
  cli::test::WriteText(dir.File("c.yaml"),
                       "mission: m.yaml\nguidance: {mode: open-loop, bank_deg: 40}\n"
                       "trials: 0x8\nseed: 7\ndispersions: {}\nretention: all\n");
  cli::test::ExpectBadInput(
      cli::test::RunCorridor({"run", dir.File("c.yaml"), "--out", dir.File("s.h5")}),
      {"c.yaml:3", "trials"});
  cli::test::WriteText(dir.File("c.yaml"),
                       "mission: m.yaml\nguidance: {mode: open-loop, bank_deg: 40}\n"
                       "trials: 8\nseed: 7\ndispersions: {}\nretention: ~\n");
  cli::test::ExpectBadInput(
      cli::test::RunCorridor({"run", dir.File("c.yaml"), "--out", dir.File("s.h5")}),
      {"c.yaml:6", "retention"});
  // A directory named as the campaign's mission says so.
  fs::create_directory(dir.File("missions"));
  cli::test::WriteText(dir.File("c.yaml"),
                       "mission: missions\nguidance: {mode: open-loop, bank_deg: 40}\n"
                       "trials: 8\nseed: 7\nretention: all\n");
  cli::test::ExpectBadInput(
      cli::test::RunCorridor({"run", dir.File("c.yaml"), "--out", dir.File("s.h5")}),
      {"c.yaml:1", "is a directory"});
  EXPECT_FALSE(fs::exists(dir.File("s.h5")));
}

}  // namespace
}  // namespace corridor
