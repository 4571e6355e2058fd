// Regression tests of the refusal to run as one of several launcher ranks in
// a build without MPI (issue 17, item 8).
#include "montecarlo/mpi_runner.h"

#include <gtest/gtest.h>

#include <map>
#include <string>

#include "core/common/error.h"

namespace corridor::montecarlo {
namespace {

EnvironmentLookup Env(std::map<std::string, std::string> vars) {
  return [vars = std::move(vars)](const char* name) -> const char* {
    const auto it = vars.find(name);
    return it == vars.end() ? nullptr : it->second.c_str();
  };
}

TEST(LauncherRanksTest, ReadsEveryLaunchersVariables) {
  EXPECT_EQ(LauncherRanks(Env({})), 1);
  EXPECT_EQ(LauncherRanks(Env({{"OMPI_COMM_WORLD_SIZE", "2"}})), 2);
  EXPECT_EQ(LauncherRanks(Env({{"OMPI_COMM_WORLD_SIZE", "1"}})), 1);
  EXPECT_EQ(LauncherRanks(Env({{"PMI_SIZE", "16"}})), 16);
  EXPECT_EQ(LauncherRanks(Env({{"MPI_LOCALNRANKS", "3"}})), 3);
  EXPECT_EQ(LauncherRanks(Env({{"MV2_COMM_WORLD_SIZE", "5"}})), 5);
  // A rank without a size: rank r means at least r + 1 processes.
  EXPECT_EQ(LauncherRanks(Env({{"PMIX_RANK", "0"}})), 1);
  EXPECT_EQ(LauncherRanks(Env({{"PMIX_RANK", "3"}})), 4);
  EXPECT_EQ(LauncherRanks(Env({{"PMI_RANK", "1"}})), 2);
  EXPECT_EQ(LauncherRanks(Env({{"OMPI_COMM_WORLD_RANK", "1"}})), 2);
  // Garbage is no evidence of a launcher.
  EXPECT_EQ(LauncherRanks(Env({{"PMI_SIZE", "many"}, {"OMPI_COMM_WORLD_SIZE", ""}})), 1);
  EXPECT_EQ(LauncherRanks(Env({{"PMI_SIZE", "-4"}})), 1);
}

TEST(RefuseRanksWithoutMpiTest, RefusesSeveralRanksOnlyWithoutMpi) {
  EXPECT_NO_THROW(RefuseRanksWithoutMpi(1, false));
  EXPECT_NO_THROW(RefuseRanksWithoutMpi(2, true));
  try {
    RefuseRanksWithoutMpi(2, false);
    FAIL() << "two ranks without MPI were not refused";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("one of 2 ranks"), std::string::npos) << what;
    EXPECT_NE(what.find("-DCORRIDOR_WITH_MPI=ON"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace corridor::montecarlo
