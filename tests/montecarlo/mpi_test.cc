// A two-rank MPI campaign equals the single-process store. Skipped when this
// build has no MPI support or mpirun is not installed.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "montecarlo/mpi_runner.h"
#include "montecarlo/runner.h"
#include "tests/montecarlo/test_util.h"

namespace corridor::montecarlo {
namespace {

using testing::CampaignText;
using testing::ExpectSameStore;
using testing::ScratchDir;
using testing::WriteCampaign;

TEST(Mpi, TwoRanksGiveTheSingleProcessStore) {
  if (!MpiAvailable()) GTEST_SKIP() << "built without CORRIDOR_WITH_MPI";
  if (std::system("command -v mpirun > /dev/null 2>&1") != 0) GTEST_SKIP() << "no mpirun";
  ScratchDir dir("mpi");
  const std::string campaign =
      WriteCampaign(dir, "c.yaml", CampaignText(70, "{worst: 4, metric: margin_min}"));
  RunOptions o;
  o.out_path = dir / "single.h5";
  o.threads = 1;
  o.progress = false;
  RunCampaign(LoadCampaign(campaign), o);

  const std::string command = "mpirun --allow-run-as-root --oversubscribe -np 2 " +
                              std::string(CORRIDOR_BINARY) + " run " + campaign + " --out " +
                              (dir / "ranks.h5") + " --threads 1 --quiet > /dev/null 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  ExpectSameStore(dir / "single.h5", dir / "ranks.h5");
}

}  // namespace
}  // namespace corridor::montecarlo
