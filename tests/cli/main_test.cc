// Tests of cli/main.cc through the `corridor` binary: the exit code of the
// command is the exit code of the process, and a command that fails (which
// main ends with _Exit, skipping the library exit handlers) still delivers
// everything it wrote to stdout. stdout is a pipe here, so it is fully
// buffered: only the flush before _Exit brings the text out.
#include <gtest/gtest.h>

#include <string>

#include "tests/cli/cli_test_util.h"

namespace corridor::cli::test {
namespace {

TEST(Main, AFailedCheckExitsOneWithItsWholeReportOnStdout) {
  ScratchDir dir;
  const std::string store = dir.File("s.h5");
  ASSERT_EQ(RunOpenLoopCampaign(dir, "c.yaml", "20", 4, store).exit_code, 0);
  // Every flight misses the target by more than a metre (its own miss
  // distances are positive), and by less than 1e12 m.
  WriteText(dir.File("fails.yaml"),
            "criteria:\n  - {metric: miss_distance_m, statistic: max, at_most: 1}\n");
  WriteText(dir.File("holds.yaml"),
            "criteria:\n  - {metric: miss_distance_m, statistic: max, at_most: 1.0e12}\n");
  const RunResult fails = RunCorridor({"check", store, "--criteria", dir.File("fails.yaml")});
  const RunResult holds = RunCorridor({"check", store, "--criteria", dir.File("holds.yaml")});
  EXPECT_EQ(fails.exit_code, 1) << fails;
  EXPECT_EQ(holds.exit_code, 0) << holds;
  const std::string head = "store     " + store + " (4 trials, 0 failed)\n";
  EXPECT_EQ(fails.out.rfind(head, 0), 0u) << fails;
  EXPECT_EQ(holds.out.rfind(head, 0), 0u) << holds;
  const std::string fail_tail = "\n0 of 1 criteria hold\n";
  const std::string hold_tail = "\n1 of 1 criteria hold\n";
  ASSERT_GE(fails.out.size(), fail_tail.size()) << fails;
  EXPECT_EQ(fails.out.substr(fails.out.size() - fail_tail.size()), fail_tail) << fails;
  ASSERT_GE(holds.out.size(), hold_tail.size()) << holds;
  EXPECT_EQ(holds.out.substr(holds.out.size() - hold_tail.size()), hold_tail) << holds;
}

TEST(Main, BadInputExitsTwoAndSuccessZero) {
  ScratchDir dir;
  const RunResult bad = RunCorridor({"run", dir.File("missing.yaml"), "--quiet"});
  EXPECT_EQ(bad.exit_code, 2) << bad;
  EXPECT_NE(bad.err.find("missing.yaml"), std::string::npos) << bad;
  const RunResult ok = RunCorridor({"--version"});
  EXPECT_EQ(ok.exit_code, 0) << ok;
}

}  // namespace
}  // namespace corridor::cli::test
