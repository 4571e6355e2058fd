// Tests of cli/run_command.cc through the `corridor` binary: the summary it
// prints against the store it wrote (read back with reports::ReadStore), the
// --trials override, the default store name, a resume of a complete store,
// and the flag checks (--checkpoint-s is the command's own; --threads is
// checked by the command and again by the campaign writer). The sequential
// stop (--stop-when-decided) is tested in tests/reports/commands_test.cc.
#include <gtest/gtest.h>

#include <cstdlib>
#include <regex>
#include <string>

#include "reports/store_reader.h"
#include "tests/cli/cli_test_util.h"

namespace corridor::cli::test {
namespace {

TEST(RunCommand, TheSummaryMatchesTheStore) {
  ScratchDir dir;
  const std::string store = dir.File("s.h5");
  const RunResult r = RunOpenLoopCampaign(dir, "c.yaml", "20", 6, store);
  ASSERT_EQ(r.exit_code, 0) << r;
  EXPECT_EQ(r.err, "") << r;  // --quiet: no progress
  EXPECT_TRUE(std::regex_match(
      r.out,
      std::regex("store            " + std::regex_replace(store, std::regex(R"([.])"), R"(\.)") +
                 "\n"
                 "trials           6 of 6 stored \\(6 flown now, 0 failed\\)\n"
                 "wall time        [0-9]+\\.[0-9]{2} s on [0-9]+ thread\\(s\\) x 1 "
                 "rank\\(s\\)\n")))
      << r;
  const reports::Store s = reports::ReadStore(store);
  EXPECT_EQ(s.trials(), 6u);
  EXPECT_EQ(s.trials_planned, 6);
  EXPECT_EQ(s.complete, std::optional<bool>(true));

  // Resuming a complete store flies nothing and says so.
  const RunResult again =
      RunCorridor({"run", dir.File("c.yaml"), "--out", store, "--resume", "--quiet"});
  ASSERT_EQ(again.exit_code, 0) << again;
  EXPECT_EQ(again.out, "campaign complete already: 6 of 6 trials stored in " + store + "\n");
  EXPECT_EQ(reports::ReadStore(store).trials(), 6u);
}

TEST(RunCommand, TrialsOverridesTheCampaignCount) {
  ScratchDir dir;
  ASSERT_EQ(RunOpenLoopCampaign(dir, "c.yaml", "20", 6, dir.File("six.h5")).exit_code, 0);
  const RunResult r = RunCorridor(
      {"run", dir.File("c.yaml"), "--out", dir.File("three.h5"), "--trials", "3", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r;
  EXPECT_NE(r.out.find("trials           3 of 3 stored (3 flown now, 0 failed)\n"),
            std::string::npos)
      << r;
  const reports::Store s = reports::ReadStore(dir.File("three.h5"));
  EXPECT_EQ(s.trials(), 3u);
  EXPECT_EQ(s.trials_planned, 3);
}

TEST(RunCommand, TheDefaultStoreIsNamedAfterTheCampaignInTheCurrentDirectory) {
  ScratchDir dir;
  ASSERT_EQ(RunOpenLoopCampaign(dir, "gate-7.yaml", "20", 2, dir.File("first.h5")).exit_code, 0);
  fs::create_directory(dir.path() / "cwd");
  const std::string command = "cd " + ShellQuote(dir.File("cwd")) + " && " +
                              ShellQuote(CORRIDOR_BINARY) + " run " +
                              ShellQuote(dir.File("gate-7.yaml")) + " --quiet >/dev/null 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  EXPECT_EQ(reports::ReadStore(dir.File("cwd/gate-7.h5")).trials(), 2u);
}

TEST(RunCommand, ThreadAndCheckpointFlagsAreChecked) {
  ScratchDir dir;
  ASSERT_EQ(RunOpenLoopCampaign(dir, "c.yaml", "20", 1, dir.File("one.h5")).exit_code, 0);
  const std::string out = dir.File("never.h5");
  for (const char* threads : {"-1", "1025"}) {
    SCOPED_TRACE(threads);
    ExpectBadInput(RunCorridor({"run", dir.File("c.yaml"), "--out", out, "--threads", threads}),
                   {"--threads", "[1, 1024]", threads});
  }
  ExpectBadInput(RunCorridor({"run", dir.File("c.yaml"), "--out", out, "--checkpoint-s", "-1"}),
                 {"--checkpoint-s", "non-negative"});
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace corridor::cli::test
