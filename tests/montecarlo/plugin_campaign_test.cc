// Plug-in guidance through `corridor run` (montecarlo/campaign.cc's factory):
// a law that fails some trials leaves a complete store with those trials
// recorded as guidance failures; a broken library exits 2 before any file is
// written.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "core/h5/h5.h"
#include "montecarlo/campaign.h"
#include "montecarlo/store.h"
#include "tests/montecarlo/test_util.h"

namespace corridor::montecarlo {
namespace {

namespace fs = std::filesystem;
using testing::CampaignText;
using testing::ScratchDir;
using testing::WriteCampaign;

std::string PluginDir() { return (fs::path(CORRIDOR_BINARY).parent_path() / "plugins").string(); }

// The test campaign with its open-loop guidance replaced by `guidance`.
std::string WithGuidance(int trials, const std::string& guidance) {
  std::string text = CampaignText(trials, "failures");
  const std::string open = "guidance: {mode: open-loop, bank_deg: 40}";
  text.replace(text.find(open), open.size(), "guidance: " + guidance);
  return text;
}

int RunCorridor(const std::string& campaign, const std::string& out) {
  const std::string command = std::string(CORRIDOR_BINARY) + " run " + campaign + " --out " + out +
                              " --threads 2 --quiet > /dev/null 2>&1";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(PluginCampaign, FailingTrialsAreRecordedAndTheCampaignGoesOn) {
  ScratchDir dir("plugin-fail");
  // Trials whose dispersed entry speed is above the nominal 7450 m/s fail
  // at their first cycle (the test law returns an error there).
  const std::string campaign =
      WriteCampaign(dir, "c.yaml",
                    WithGuidance(12, "{mode: plugin, library: " + PluginDir() +
                                         "/libcorridor_test_plugin.so, cycles: 5, settings: "
                                         "{bank_deg: 40, fail_above_speed_m_s: 7450}}"));
  const std::string store = dir / "s.h5";
  ASSERT_EQ(RunCorridor(campaign, store), 0);
  const StoreInfo info = ReadStoreInfo(store);
  EXPECT_EQ(info.trials_stored, 12);
  int failed = 0, ok = 0;
  for (std::int64_t k = 0; k < 12; ++k) {
    const std::optional<TrialRecord> r = ReadStoredTrial(store, k);
    ASSERT_TRUE(r.has_value()) << k;
    if (r->status == static_cast<int>(guidance::TrialStatus::kGuidanceFailure)) {
      ++failed;
      EXPECT_NE(r->failure_reason.find("entry speed above the test law's limit"), std::string::npos)
          << r->failure_reason;
      EXPECT_TRUE(r->cycles.empty());
    } else {
      EXPECT_EQ(r->status, 0) << r->failure_reason;
      EXPECT_EQ(r->cycles.size(), 5u);
      ++ok;
    }
  }
  // The speed dispersion is uniform over +-20 m/s: both kinds occur.
  EXPECT_GT(failed, 0);
  EXPECT_GT(ok, 0);
}

TEST(PluginCampaign, BrokenLibrariesExitTwoAndWriteNothing) {
  ScratchDir dir("plugin-broken");
  for (const std::string& library :
       {std::string("libcorridor_test_plugin_missing_symbol.so"),
        std::string("libcorridor_test_plugin_wrong_version.so"), std::string("no-such.so")}) {
    const std::string campaign = WriteCampaign(
        dir, "c.yaml",
        WithGuidance(4, "{mode: plugin, library: " + PluginDir() + "/" + library + "}"));
    const std::string store = dir / "s.h5";
    EXPECT_EQ(RunCorridor(campaign, store), 2) << library;
    EXPECT_FALSE(fs::exists(store)) << library;
    EXPECT_FALSE(fs::exists(store + ".journal")) << library;
  }
}

// The example FNPEG-family predictor-corrector (examples/plugins/fnpeg),
// built by the test suite, through `corridor run`: it nulls the predicted
// range error at the final time, so the reachable trials of a small
// campaign end within a few km of the target (0.7 to 12.7 km here with 40
// cycles; Table 6.1, 200 trials, 80 cycles: median 1.8 km, docs/plugins.md).
TEST(PluginCampaign, TheExamplePredictorCorrectorFliesASmallCampaign) {
  ScratchDir dir("plugin-fnpeg");
  const std::string campaign = WriteCampaign(
      dir, "c.yaml",
      WithGuidance(6, "{mode: plugin, library: " + PluginDir() +
                          "/libcorridor_fnpeg.so, cycles: 40, settings: {final_bank_deg: 40}}"));
  const std::string store = dir / "s.h5";
  ASSERT_EQ(RunCorridor(campaign, store), 0);
  int reachable = 0;
  for (std::int64_t k = 0; k < 6; ++k) {
    const std::optional<TrialRecord> r = ReadStoredTrial(store, k);
    ASSERT_TRUE(r.has_value()) << k;
    EXPECT_EQ(r->status, 0) << r->failure_reason;
    EXPECT_EQ(r->cycles.size(), 40u);
    // Trials whose full-lift-up flight falls short of the target (trial 3
    // here, by 246 km) are out of any law's reach; the others end close.
    if (r->Value("lift_up_range_margin_m") > 0.0) {
      EXPECT_LT(r->Value("miss_distance_m"), 20e3) << k;
      ++reachable;
    }
    EXPECT_DOUBLE_EQ(r->Value("final_time_s"), 1600.0);
  }
  EXPECT_GE(reachable, 4);
}

// `corridor rerun STORE --trial K` run from `cwd`; its exit code.
int RerunCorridor(const std::string& cwd, const std::string& store) {
  const std::string command = "cd '" + cwd + "' && " + std::string(CORRIDOR_BINARY) + " rerun '" +
                              store + "' --trial 1 > /dev/null 2>&1";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// A campaign naming its plug-in by a path relative to the campaign file:
// rerun resolves it against the campaign's folder, as run did, from any
// current directory (the store records the folder as `campaign_dir`). A
// store without that record (written before it existed) resolves it against
// the current directory, as rerun always did.
TEST(PluginCampaign, RerunResolvesARelativeLibraryAgainstTheCampaignFolder) {
  ScratchDir dir("plugin-rerun");
  fs::create_directories(dir / "lib");
  fs::create_directories(dir / "elsewhere");
  fs::copy_file(PluginDir() + "/libcorridor_test_plugin.so", dir / "lib/law.so");
  const std::string campaign = WriteCampaign(
      dir, "c.yaml",
      WithGuidance(3, "{mode: plugin, library: lib/law.so, cycles: 5, settings: {bank_deg: 40}}"));
  const std::string store = dir / "s.h5";
  ASSERT_EQ(RunCorridor(campaign, store), 0);
  EXPECT_EQ(ReadStoreInfo(store).campaign_dir,
            fs::absolute(dir.path()).lexically_normal().string());
  EXPECT_EQ(RerunCorridor(dir / "elsewhere", store), 0);
  EXPECT_EQ(RerunCorridor(dir.path().string(), store), 0);

  const std::string old = dir / "old.h5";
  fs::copy_file(store, old);
  h5::File::Open(old, h5::OpenMode::kReadWrite).DeleteAttribute("campaign_dir");
  EXPECT_EQ(ReadStoreInfo(old).campaign_dir, "");
  EXPECT_EQ(RerunCorridor(dir.path().string(), old), 0);
  EXPECT_EQ(RerunCorridor(dir / "elsewhere", old), 2);
}

// The shipped campaign names the example by a path relative to itself,
// into the default build folder.
TEST(PluginCampaign, TheShippedCampaignFindsTheExampleInTheDefaultBuild) {
  if (fs::path(CORRIDOR_BINARY).parent_path() != fs::path(CORRIDOR_SOURCE_DIR) / "build") {
    GTEST_SKIP() << "not the default build folder";
  }
  const CampaignConfig c =
      LoadCampaign(std::string(CORRIDOR_SOURCE_DIR) + "/configs/campaigns/table6-1-fnpeg.yaml");
  EXPECT_EQ(c.guidance_mode, "plugin");
  EXPECT_EQ(c.dispersions.InputNames().size(), 9u);
}

}  // namespace
}  // namespace corridor::montecarlo
