// The strict YAML reader: every accessor returns the value written in the
// file, and every kind of bad input throws InputError naming the source, the
// 1-based line, the dotted field path and what was expected.
#include "core/common/config_node.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/common/error.h"

namespace corridor {
namespace {

// Runs `f`, which must throw InputError, and returns the error.
template <typename F>
InputError Catch(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError thrown";
  return InputError("", 0, "", "");
}

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

const char* const kText =
    "name: rlv\n"                    // line 1
    "vehicle:\n"                     // line 2
    "  mass_kg: 104305\n"            // line 3
    "  aero: {cl: 0.5, cd: 0.25}\n"  // line 4
    "  flaps: true\n"                // line 5
    "steps: 40\n"                    // line 6
    "weights: [1.0, -2.5, 3e2]\n"    // line 7
    "mode: offline\n"                // line 8
    "nothing: ~\n"                   // line 9
    "word: abc\n";                   // line 10

ConfigNode Root() { return ConfigNode::LoadString(kText, "test.yaml"); }

TEST(ConfigNode, ReadsTheValuesWritten) {
  const ConfigNode root = Root();
  EXPECT_EQ(root.source(), "test.yaml");
  EXPECT_EQ(root.path(), "");
  EXPECT_EQ(root.GetString("name"), "rlv");
  EXPECT_EQ(root.Child("vehicle").GetDouble("mass_kg"), 104305.0);
  EXPECT_EQ(root.Child("vehicle").Child("aero").GetDouble("cd"), 0.25);
  EXPECT_TRUE(root.Child("vehicle").GetBool("flaps"));
  EXPECT_EQ(root.GetInt("steps"), 40);
  EXPECT_EQ(root.GetDoubleList("weights"), (std::vector<double>{1.0, -2.5, 300.0}));
  EXPECT_EQ(root.GetEnum("mode", {"offline", "online"}), "offline");
  EXPECT_EQ(root.Keys(), (std::vector<std::string>{"name", "vehicle", "steps", "weights", "mode",
                                                   "nothing", "word"}));
  EXPECT_EQ(root.Child("vehicle").Keys(), (std::vector<std::string>{"mass_kg", "aero", "flaps"}));
  EXPECT_EQ(root.Child("weights").size(), 3u);
  EXPECT_EQ(root.Child("weights").Element(2).AsDouble(), 300.0);
  EXPECT_EQ(root.Child("weights").Element(1).path(), "weights[1]");
  EXPECT_EQ(root.Child("vehicle").Child("aero").path(), "vehicle.aero");
}

TEST(ConfigNode, LinesAreOneBasedAndPointAtTheValue) {
  const ConfigNode root = Root();
  EXPECT_EQ(root.Child("name").line(), 1);
  EXPECT_EQ(root.Child("vehicle").Child("mass_kg").line(), 3);
  EXPECT_EQ(root.Child("vehicle").Child("aero").Child("cd").line(), 4);
  EXPECT_EQ(root.Child("steps").line(), 6);
  EXPECT_EQ(root.Child("word").line(), 10);
}

TEST(ConfigNode, DefaultsApplyOnlyWhenTheKeyIsAbsent) {
  const ConfigNode root = Root();
  EXPECT_EQ(root.GetDouble("absent", 1.25), 1.25);
  EXPECT_EQ(root.GetInt("absent", -3), -3);
  EXPECT_FALSE(root.GetBool("absent", false));
  EXPECT_EQ(root.GetString("absent", "dflt"), "dflt");
  EXPECT_EQ(root.GetEnum("absent", {"a", "b"}, "b"), "b");
  EXPECT_EQ(root.GetDoubleIn("absent", 0.0, 1.0, 0.5), 0.5);
  EXPECT_EQ(root.GetIntIn("absent", 0, 9, 4), 4);
  // A null value (`~` or nothing) is not silently the default: it is an
  // error naming the field (issue 17), even where a default exists.
  EXPECT_TRUE(root.Has("nothing"));
  const InputError null_value = Catch([&] { root.GetDouble("nothing", 2.0); });
  EXPECT_EQ(null_value.field(), "nothing");
  EXPECT_EQ(null_value.line(), 9);
  EXPECT_TRUE(Contains(null_value.what(), "found nothing")) << null_value.what();
  // A present key is read, not defaulted.
  EXPECT_EQ(root.GetInt("steps", -1), 40);
  EXPECT_EQ(root.GetDouble("steps", -1.0), 40.0);
  EXPECT_EQ(root.GetString("name", "x"), "rlv");
  EXPECT_TRUE(root.Child("vehicle").GetBool("flaps", false));
  // A present key of the wrong type is an error even with a default.
  const InputError e = Catch([&] { root.GetDouble("word", 1.0); });
  EXPECT_EQ(e.field(), "word");
  EXPECT_EQ(e.line(), 10);
  EXPECT_FALSE(root.Has("absent"));
  EXPECT_TRUE(root.Has("steps"));
  EXPECT_FALSE(root.Child("steps").Has("anything"));  // a scalar has no keys
}

TEST(ConfigNode, WrongTypesNameTheFieldLineAndExpectation) {
  const ConfigNode root = Root();
  InputError e = Catch([&] { root.GetDouble("word"); });
  EXPECT_EQ(e.source(), "test.yaml");
  EXPECT_EQ(e.line(), 10);
  EXPECT_EQ(e.field(), "word");
  EXPECT_TRUE(Contains(e.what(), "test.yaml:10")) << e.what();
  EXPECT_TRUE(Contains(e.what(), "field 'word'")) << e.what();
  EXPECT_TRUE(Contains(e.what(), "expected a number (in decimal notation), found 'abc'")) << e.what();

  e = Catch([&] { root.Child("vehicle").Child("aero").GetInt("cl"); });
  EXPECT_EQ(e.field(), "vehicle.aero.cl");
  EXPECT_EQ(e.line(), 4);
  EXPECT_TRUE(Contains(e.what(), "expected an integer")) << e.what();

  e = Catch([&] { root.GetBool("steps"); });
  EXPECT_EQ(e.field(), "steps");
  EXPECT_TRUE(Contains(e.what(), "expected true or false")) << e.what();

  e = Catch([&] { root.GetString("vehicle"); });
  EXPECT_EQ(e.field(), "vehicle");
  EXPECT_TRUE(Contains(e.what(), "expected a string, found a mapping")) << e.what();

  e = Catch([&] { root.GetDouble("weights"); });
  EXPECT_TRUE(Contains(e.what(), "expected a number, found a list")) << e.what();

  e = Catch([&] { root.GetDoubleList("name"); });
  EXPECT_EQ(e.field(), "name");
  EXPECT_TRUE(Contains(e.what(), "expected a list, found 'rlv'")) << e.what();

  e = Catch([&] { root.Child("name").Child("x"); });
  EXPECT_EQ(e.field(), "name");
  EXPECT_TRUE(Contains(e.what(), "expected a mapping")) << e.what();

  e = Catch([&] { root.Child("weights").Element(3); });
  EXPECT_EQ(e.field(), "weights");
  EXPECT_TRUE(Contains(e.what(), "expected at least 4 elements")) << e.what();
}

TEST(ConfigNode, ListElementsAreCheckedOneByOne) {
  const ConfigNode c = ConfigNode::LoadString("w: [1, 2, x, 4]\n", "l.yaml");
  const InputError e = Catch([&] { c.GetDoubleList("w"); });
  EXPECT_EQ(e.field(), "w[2]");
  EXPECT_EQ(e.line(), 1);
}

TEST(ConfigNode, NonFiniteAndNonDecimalNumbersAreRejected) {
  const ConfigNode c = ConfigNode::LoadString(
      "a: .inf\nb: -.inf\nc: .nan\nd: 0x8\ne: \"40\"\n", "n.yaml");
  for (const char* key : {"a", "b", "c", "d"}) {
    const InputError e = Catch([&] { c.GetDouble(key); });
    EXPECT_EQ(e.field(), key);
    EXPECT_TRUE(Contains(e.what(), "expected a number (in decimal notation)")) << e.what();
  }
  const InputError quoted = Catch([&] { c.GetDouble("e"); });
  EXPECT_EQ(quoted.field(), "e");
  EXPECT_TRUE(Contains(quoted.what(), "found the quoted string '40'")) << quoted.what();
}

TEST(ConfigNode, IntegersAreNotTruncated) {
  const ConfigNode c = ConfigNode::LoadString("a: 2.5\nb: -7\nc: 9000000000\n", "i.yaml");
  EXPECT_EQ(Catch([&] { c.GetInt("a"); }).field(), "a");
  EXPECT_EQ(c.GetInt("b"), -7);
  EXPECT_EQ(c.GetInt("c"), 9000000000LL);  // needs more than 32 bits
}

TEST(ConfigNode, MissingFieldsAreNamedByTheirFullPath) {
  const ConfigNode root = Root();
  InputError e = Catch([&] { root.Child("vehicle").GetDouble("area_m2"); });
  EXPECT_EQ(e.field(), "vehicle.area_m2");
  EXPECT_EQ(e.line(), 3);  // where the mapping that lacks it begins (its first key)
  EXPECT_TRUE(Contains(e.what(), "required field is missing")) << e.what();
  e = Catch([&] { root.GetString("nothing"); });
  EXPECT_EQ(e.field(), "nothing");
  EXPECT_TRUE(Contains(e.what(), "expected a string, found nothing")) << e.what();
  EXPECT_FALSE(root.OptionalChild("absent").has_value());
  ASSERT_TRUE(root.OptionalChild("steps").has_value());
  EXPECT_EQ(root.OptionalChild("steps")->AsInt(), 40);
  EXPECT_EQ(root.OptionalChild("steps")->path(), "steps");
}

TEST(ConfigNode, RangesAreInclusiveAndStatedInTheMessage) {
  const ConfigNode c = ConfigNode::LoadString("lo: 0\nhi: 1\nout: 1.5\nn: 10\n", "r.yaml");
  EXPECT_EQ(c.GetDoubleIn("lo", 0.0, 1.0), 0.0);
  EXPECT_EQ(c.GetDoubleIn("hi", 0.0, 1.0), 1.0);
  InputError e = Catch([&] { c.GetDoubleIn("out", 0.0, 1.0); });
  EXPECT_EQ(e.field(), "out");
  EXPECT_EQ(e.line(), 3);
  EXPECT_TRUE(Contains(e.what(), "expected a number in [0, 1], found 1.5")) << e.what();
  e = Catch([&] { c.GetDoubleIn("lo", 0.5, 1.0); });
  EXPECT_TRUE(Contains(e.what(), "in [0.5, 1], found 0")) << e.what();
  e = Catch([&] { c.GetDoubleIn("out", 0.0, 1.0, 0.5); });  // present: checked
  EXPECT_EQ(e.field(), "out");
  EXPECT_EQ(c.GetIntIn("n", 10, 10), 10);
  EXPECT_EQ(c.GetIntIn("n", 1, 10), 10);
  EXPECT_EQ(c.GetIntIn("n", 10, 20), 10);
  e = Catch([&] { c.GetIntIn("n", 11, 20); });
  EXPECT_TRUE(Contains(e.what(), "expected an integer in [11, 20], found 10")) << e.what();
  e = Catch([&] { c.GetIntIn("n", 0, 9, 5); });
  EXPECT_EQ(e.line(), 4);
}

TEST(ConfigNode, EnumsListTheAllowedValues) {
  const ConfigNode root = Root();
  const InputError e = Catch([&] { root.GetEnum("mode", {"online", "open-loop"}); });
  EXPECT_EQ(e.field(), "mode");
  EXPECT_EQ(e.line(), 8);
  EXPECT_TRUE(Contains(e.what(), "expected one of online, open-loop, found 'offline'")) << e.what();
  EXPECT_EQ(Catch([&] { root.GetEnum("mode", {"a"}, "a"); }).field(), "mode");
}

TEST(ConfigNode, UnknownKeysAreRejectedWithTheAllowedList) {
  const ConfigNode root = Root();
  EXPECT_NO_THROW(root.Child("vehicle").ExpectOnly({"mass_kg", "aero", "flaps"}));
  EXPECT_NO_THROW(root.Child("vehicle").ExpectOnly({"flaps", "aero", "mass_kg", "extra"}));
  const InputError e = Catch([&] { root.Child("vehicle").ExpectOnly({"mass_kg", "flaps"}); });
  EXPECT_EQ(e.field(), "vehicle.aero");
  EXPECT_EQ(e.line(), 4);
  EXPECT_TRUE(Contains(e.what(), "unknown key; expected one of: mass_kg, flaps")) << e.what();
  const std::vector<std::string> allowed = {"cl"};
  const InputError f = Catch([&] { root.Child("vehicle").Child("aero").ExpectOnly(allowed); });
  EXPECT_EQ(f.field(), "vehicle.aero.cd");
  EXPECT_EQ(Catch([&] { root.Child("steps").ExpectOnly({"a"}); }).field(), "steps");
}

TEST(ConfigNode, DuplicateKeysAreRejected) {
  const ConfigNode c = ConfigNode::LoadString("a: 1\nb: 2\na: 3\n", "d.yaml");
  const InputError e = Catch([&] { c.ExpectOnly({"a", "b"}); });
  EXPECT_EQ(e.field(), "a");
  EXPECT_EQ(e.line(), 3);
  EXPECT_TRUE(Contains(e.what(), "duplicate key")) << e.what();
}

TEST(ConfigNode, FailLocatesTheMessage) {
  const ConfigNode root = Root();
  InputError e = Catch([&] { root.Child("vehicle").FailAt("mass_kg", "expected less mass"); });
  EXPECT_EQ(e.field(), "vehicle.mass_kg");
  EXPECT_EQ(e.line(), 3);
  EXPECT_EQ(std::string(e.what()), "test.yaml:3: field 'vehicle.mass_kg': expected less mass");
  e = Catch([&] { root.Child("vehicle").FailAt("area_m2", "expected an area"); });
  EXPECT_EQ(e.field(), "vehicle.area_m2");
  EXPECT_EQ(e.line(), 3);  // an absent key is located where its mapping begins
  e = Catch([&] { root.Fail("top"); });
  EXPECT_EQ(e.field(), "");
  EXPECT_EQ(std::string(e.what()), "test.yaml:1: top");
}

TEST(ConfigNode, BadDocumentsAreInputErrors) {
  InputError e = Catch([] { ConfigNode::LoadString("a: [1, 2\nb: 3\n", "bad.yaml"); });
  EXPECT_EQ(e.source(), "bad.yaml");
  EXPECT_GT(e.line(), 0);
  EXPECT_TRUE(Contains(e.what(), "not valid YAML")) << e.what();
  e = Catch([] { ConfigNode::LoadString("- 1\n- 2\n", "seq.yaml"); });
  EXPECT_TRUE(Contains(e.what(), "expected a YAML mapping at the top level")) << e.what();
  e = Catch([] { ConfigNode::LoadString("", "empty.yaml"); });
  EXPECT_TRUE(Contains(e.what(), "expected a YAML mapping")) << e.what();
  e = Catch([] { ConfigNode::LoadString("just a scalar", "s.yaml"); });
  EXPECT_TRUE(Contains(e.what(), "expected a YAML mapping")) << e.what();
}

TEST(ConfigNode, LoadFileReadsTheFileAndNamesIt) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("corridor-config-node-" + std::to_string(::getpid()) + ".yaml"))
                               .string();
  {
    std::ofstream out(path);
    out << "x: 1.5\ny: [2]\n";
  }
  const ConfigNode c = ConfigNode::LoadFile(path);
  EXPECT_EQ(c.source(), path);
  EXPECT_EQ(c.GetDouble("x"), 1.5);
  const InputError e = Catch([&] { c.GetString("y"); });
  EXPECT_EQ(e.source(), path);
  EXPECT_EQ(e.line(), 2);
  std::filesystem::remove(path);
  const InputError missing = Catch([&] { ConfigNode::LoadFile(path); });
  EXPECT_EQ(missing.source(), path);
  EXPECT_TRUE(Contains(missing.what(), "the file does not exist")) << missing.what();
}

}  // namespace
}  // namespace corridor
