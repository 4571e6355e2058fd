// End-to-end tests of cli/commands.cc, the dispatcher shared by every
// subcommand: --version, --help on the program and on every subcommand, and
// the mapping of command-line parse errors to exit code 2 with a message on
// stderr and nothing on stdout.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "corridor/version.h"
#include "tests/cli/cli_test_util.h"

namespace corridor::cli::test {
namespace {

// Every subcommand of the contract (architecture.md, "Command line").
const std::vector<std::string>& Subcommands() {
  static const std::vector<std::string> names = {"optimize", "simulate", "socp",  "run",
                                                 "rerun",    "report",   "check", "compare"};
  return names;
}

TEST(Commands, VersionPrintsTheVersionOnStdout) {
  const RunResult r = RunCorridor({"--version"});
  EXPECT_EQ(r.exit_code, 0) << r;
  EXPECT_EQ(r.out, std::string("corridor ") + kVersion + "\n") << r;
  EXPECT_EQ(r.err, "") << r;
}

TEST(Commands, TopLevelHelpExitsZeroAndListsEverySubcommand) {
  for (const char* flag : {"--help", "-h"}) {
    const RunResult r = RunCorridor({flag});
    EXPECT_EQ(r.exit_code, 0) << r;
    EXPECT_EQ(r.err, "") << r;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << r;
    EXPECT_NE(r.out.find("--version"), std::string::npos) << r;
    for (const std::string& name : Subcommands()) {
      EXPECT_NE(r.out.find(name), std::string::npos) << name << " missing from\n" << r;
    }
  }
}

TEST(Commands, HelpExitsZeroForEverySubcommand) {
  for (const std::string& name : Subcommands()) {
    SCOPED_TRACE(name);
    const RunResult r = RunCorridor({name, "--help"});
    EXPECT_EQ(r.exit_code, 0) << r;
    EXPECT_EQ(r.err, "") << r;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << r;
    EXPECT_NE(r.out.find(name), std::string::npos) << r;
    EXPECT_NE(r.out.find("--help"), std::string::npos) << r;
  }
}

// The options the contract names for each command appear in its help.
// `simulate` is checked separately (simulate_command_test.cc).
TEST(Commands, HelpListsTheContractOptions) {
  const std::vector<std::pair<std::string, std::vector<std::string>>> expected = {
      {"optimize", {"--objective", "--algorithm", "--nodes", "--out", "--export-socp", "--json"}},
      {"socp", {"--json", "--repeat"}},
      {"run", {"--trials", "--threads", "--out", "--resume"}},
      {"rerun", {"--trial", "--out", "--json"}},
      {"report", {"--out", "--json"}},
      {"check", {"--criteria", "--junit"}},
      {"compare", {"--json"}},
  };
  for (const auto& [name, options] : expected) {
    const RunResult r = RunCorridor({name, "--help"});
    ASSERT_EQ(r.exit_code, 0) << r;
    for (const std::string& option : options) {
      EXPECT_NE(r.out.find(option), std::string::npos)
          << "'" << name << " --help' does not list " << option << "\n"
          << r;
    }
  }
}

TEST(Commands, NoSubcommandIsBadUsage) { ExpectBadInput(RunCorridor({}), {"subcommand"}); }

// The message does not name the unknown word (CLI11 reports the missing
// subcommand first); the exit code and the pointer to --help are what count.
TEST(Commands, UnknownSubcommandIsBadUsage) {
  ExpectBadInput(RunCorridor({"frobnicate"}), {"--help"});
}

TEST(Commands, UnknownTopLevelFlagIsBadUsage) {
  ExpectBadInput(RunCorridor({"--frobnicate"}), {"--help"});
}

TEST(Commands, UnknownFlagIsBadUsageForEverySubcommand) {
  // Otherwise complete command lines, so that the unknown flag is the only
  // fault; it is rejected while parsing, before any file is opened.
  const std::vector<std::vector<std::string>> lines = {
      {"optimize", "m.yaml", "--no-such-flag"},
      {"simulate", "m.yaml", "--bank-deg", "0", "--no-such-flag"},
      {"socp", "p.cbf", "--no-such-flag"},
      {"run", "c.yaml", "--no-such-flag"},
      {"rerun", "c.h5", "--trial", "0", "--no-such-flag"},
      {"report", "c.h5", "--no-such-flag"},
      {"check", "c.h5", "--criteria", "k.yaml", "--no-such-flag"},
      {"compare", "a.h5", "b.h5", "--no-such-flag"},
  };
  ASSERT_EQ(lines.size(), Subcommands().size());
  for (const std::vector<std::string>& line : lines) {
    SCOPED_TRACE(line.front());
    ExpectBadInput(RunCorridor(line), {"--no-such-flag"});
  }
}

TEST(Commands, MissingRequiredArgumentIsBadUsageForEverySubcommand) {
  for (const std::string& name : Subcommands()) {
    SCOPED_TRACE(name);
    const RunResult r = RunCorridor({name});
    ExpectBadInput(r, {"required"});
  }
}

TEST(Commands, BadUsageMessagePointsToHelp) {
  const RunResult r = RunCorridor({"simulate", "--no-such-flag"});
  EXPECT_EQ(r.exit_code, 2) << r;
  EXPECT_NE(r.err.find("--help"), std::string::npos) << r;
}

}  // namespace
}  // namespace corridor::cli::test
