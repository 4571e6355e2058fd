// Tests of montecarlo/rerun.cc: a stored trial flown again from the store
// alone (its campaign, mission and data files gone) is reproduced bit for
// bit, and the record comparison names the first non-timing column that
// differs.
#include "montecarlo/rerun.h"

#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>

#include "core/common/error.h"
#include "core/h5/h5.h"
#include "montecarlo/runner.h"
#include "montecarlo/store.h"
#include "tests/montecarlo/test_util.h"

namespace corridor::montecarlo {
namespace {

using testing::CampaignText;
using testing::QuietRunOptions;
using testing::ScratchDir;
using testing::WriteCampaign;

TEST(Rerun, ReproducesAStoredTrialBitForBit) {
  ScratchDir dir("rerun");
  const CampaignConfig c =
      LoadCampaign(WriteCampaign(dir, "c.yaml", CampaignText(12, "{every: 5}", "sobol")));
  RunCampaign(c, QuietRunOptions(dir / "s.h5", 2));
  // The store alone: the campaign and mission files are gone.
  std::filesystem::remove(dir / "c.yaml");
  std::filesystem::remove(dir / "mission.yaml");
  for (const std::int64_t k : {0, 5, 7, 11}) {
    const RerunResult r = RerunTrial(dir / "s.h5", k);
    EXPECT_TRUE(r.reproduced) << "trial " << k << ": " << r.mismatch;
    ASSERT_TRUE(r.stored.has_value());
    EXPECT_EQ(r.stored->trajectory.has_value(), k % 5 == 0);
    EXPECT_GT(r.flown.outcome.trajectory.size(), 10u);
  }
  EXPECT_THROW(RerunTrial(dir / "s.h5", 12), InputError);
  EXPECT_THROW(RerunTrial(dir / "nothing.h5", 0), InputError);
}

// A store of a vehicle from tables holds copies of its CSV files
// (/mission_files): the store alone reruns its trials after the tables are
// gone, and a resume refuses a table that changed since the run started.
TEST(Rerun, ATableVehicleStoreRerunsWithoutItsTables) {
  ScratchDir dir("rerun-tables");
  const std::string src = std::string(CORRIDOR_SOURCE_DIR) + "/configs/";
  std::filesystem::create_directories(dir.path() / "missions");
  std::filesystem::create_directories(dir.path() / "vehicles/rlv");
  for (const char* f : {"alpha.csv", "cl.csv", "cd.csv"}) {
    std::filesystem::copy_file(src + "vehicles/rlv/" + f, dir / (std::string("vehicles/rlv/") + f));
  }
  std::string mission = testing::ReadFile(src + "missions/rlv-entry-tables.yaml");
  const auto at = mission.find("output_step_s: 1.0");
  ASSERT_NE(at, std::string::npos);
  mission.replace(at, 18, "output_step_s: 20.0");
  testing::WriteFile(dir / "missions/mission.yaml", mission);
  std::string campaign = CampaignText(6, "{every: 2}");
  campaign.replace(0, campaign.find('\n'), "mission: missions/mission.yaml");
  testing::WriteFile(dir / "c.yaml", campaign);
  const CampaignConfig c = LoadCampaign(dir / "c.yaml");

  // Stopped after 3 trials; a changed table refuses the resume.
  static volatile std::sig_atomic_t stop = 0;
  stop = 0;
  RunOptions o = QuietRunOptions(dir / "s.h5", 1);
  o.stop = &stop;
  o.on_commit = [](std::int64_t committed) {
    if (committed >= 3) stop = 1;
  };
  EXPECT_FALSE(RunCampaign(c, o).complete);
  const std::string cl = testing::ReadFile(dir / "vehicles/rlv/cl.csv");
  testing::WriteFile(dir / "vehicles/rlv/cl.csv", "# edited\n" + cl);
  RunOptions resume = QuietRunOptions(dir / "s.h5", 2);
  resume.resume = true;
  EXPECT_THROW(RunCampaign(LoadCampaign(dir / "c.yaml"), resume), InputError);
  testing::WriteFile(dir / "vehicles/rlv/cl.csv", cl);
  EXPECT_TRUE(RunCampaign(LoadCampaign(dir / "c.yaml"), resume).complete);
  {
    const h5::File store = h5::File::Open(dir / "s.h5", h5::OpenMode::kReadOnly);
    const h5::Group copies = store.OpenGroup("mission_files");
    EXPECT_EQ(copies.GetAttribute<std::string>("../vehicles/rlv/cl.csv"), cl);
    EXPECT_EQ(copies.AttributeNames().size(), 3u);
  }

  std::filesystem::remove_all(dir.path() / "vehicles");
  std::filesystem::remove_all(dir.path() / "missions");
  std::filesystem::remove(dir / "c.yaml");
  for (std::int64_t k = 0; k < 6; ++k) {
    const RerunResult r = RerunTrial(dir / "s.h5", k);
    EXPECT_TRUE(r.reproduced) << "trial " << k << ": " << r.mismatch;
  }
}

TEST(Rerun, DetectsADifferentRow) {
  TrialRecord a;
  a.values.assign(TrialDoubleColumns().size(), 1.0);
  TrialRecord b = a;
  EXPECT_EQ(CompareRecords(a, b), "");
  b.values.back() = 2.0;  // wall_time_s: a timing column
  EXPECT_EQ(CompareRecords(a, b), "");
  b.values[7] = 1.0 + 1e-15;
  EXPECT_NE(CompareRecords(a, b).find("miss_distance_m"), std::string::npos);
}

}  // namespace
}  // namespace corridor::montecarlo
