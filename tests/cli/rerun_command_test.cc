// Tests of cli/rerun_command.cc through the `corridor` binary: a stored
// trial reproduced, printed as JSON and written as a trajectory file; an
// index outside the store is bad input.
#include <gtest/gtest.h>

#include <string>

#include "core/h5/h5.h"
#include "tests/cli/cli_test_util.h"

namespace corridor::cli::test {
namespace {

TEST(RerunCommand, PrintsTheFlightJsonAndWritesTheTrajectory) {
  ScratchDir dir;
  const std::string store = dir.File("s.h5");
  ASSERT_EQ(RunOpenLoopCampaign(dir, "c.yaml", "40", 8, store).exit_code, 0);
  const std::string traj = dir.File("t.h5");
  const RunResult r = RunCorridor({"rerun", store, "--trial", "6", "--json", "--out", traj});
  ASSERT_EQ(r.exit_code, 0) << r;
  const nlohmann::json j = ParseOneObject(r.out);
  EXPECT_TRUE(j.at("reproduced").get<bool>());
  EXPECT_EQ(j.at("trial_index"), 6);
  EXPECT_GT(j.at("miss_distance_m").get<double>(), 0.0);
  const h5::File f = h5::File::Open(traj);
  EXPECT_GT(f.OpenDataset("/trajectory/altitude_m").Rows(), 10u);
  ExpectBadInput(RunCorridor({"rerun", store, "--trial", "8"}), {"--trial"});
}

}  // namespace
}  // namespace corridor::cli::test
