#include "montecarlo/runner.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <csignal>
#include <filesystem>

#include "core/common/error.h"
#include "core/h5/h5.h"
#include "montecarlo/rerun.h"
#include "montecarlo/store.h"
#include "tests/montecarlo/test_util.h"

namespace corridor::montecarlo {
namespace {

using testing::CampaignText;
using testing::ExpectSameStore;
using testing::QuietRunOptions;
using testing::ScratchDir;
using testing::WriteCampaign;

TEST(Runner, StoreFollowsTheSchema) {
  ScratchDir dir("schema");
  const CampaignConfig c = LoadCampaign(WriteCampaign(dir, "c.yaml", CampaignText(24)));
  const RunResult r = RunCampaign(c, QuietRunOptions(dir / "s.h5", 2));
  EXPECT_TRUE(r.complete);
  EXPECT_EQ(r.trials_stored, 24);
  EXPECT_EQ(r.trials_flown, 24);
  EXPECT_FALSE(std::filesystem::exists(dir / "s.h5.journal"));

  const h5::File f = h5::File::Open(dir / "s.h5");
  EXPECT_EQ(f.GetAttribute<std::int64_t>("seed"), 7);
  EXPECT_EQ(f.GetAttribute<std::int64_t>("trials_planned"), 24);
  EXPECT_EQ(f.GetAttribute<std::uint8_t>("complete"), 1);
  EXPECT_EQ(f.GetAttribute<std::string>("config_yaml"), c.text);
  EXPECT_EQ(f.GetAttribute<std::string>("mission_yaml"), c.mission.text);
  EXPECT_EQ(f.GetAttribute<std::string>("guidance"), "open-loop");
  EXPECT_EQ(f.GetAttribute<double>("limit_heat_rate_W_m2"), c.mission.limits.heat_rate_W_m2);
  EXPECT_EQ(f.GetAttribute<double>("target_latitude_deg"), c.mission.target.latitude_deg);

  const std::vector<std::int64_t> index = f.ReadDataset<std::int64_t>("/trials/trial_index");
  ASSERT_EQ(index.size(), 24u);
  for (std::size_t i = 0; i < index.size(); ++i) EXPECT_EQ(index[i], static_cast<std::int64_t>(i));
  EXPECT_TRUE(f.OpenDataset("/trials/trial_index").IsExtendible());
  const auto status = f.ReadDataset<std::int32_t>("/trials/status");
  EXPECT_TRUE(std::all_of(status.begin(), status.end(), [](int s) { return s == 0; }));
  EXPECT_EQ(f.OpenDataset("/trials/miss_distance_m").Units(), "m");
  EXPECT_EQ(f.OpenDataset("/trials/peak_heat_rate_W_m2").Units(), "W/m^2");
  EXPECT_EQ(f.OpenDataset("/trials/inputs/initial_speed_m_s").Units(), "m/s");
  EXPECT_EQ(f.OpenDataset("/trials/inputs/density").Units(), "1");

  // Inputs as applied: trial 5's stored density multiplier is the sampled one.
  const auto density = f.ReadDataset<double>("/trials/inputs/density");
  EXPECT_EQ(density[5], c.dispersions.Sample(7, 5, 24).values.at("density"));
  EXPECT_GT(density[5], 0.95);
  EXPECT_LT(density[5], 1.05);

  // Margins are 1 - peak / limit.
  const auto peak = f.ReadDataset<double>("/trials/peak_heat_rate_W_m2");
  const auto margin = f.ReadDataset<double>("/trials/margin_heat_rate");
  EXPECT_NEAR(margin[3], 1.0 - peak[3] / c.mission.limits.heat_rate_W_m2, 1e-12);
  EXPECT_GT(peak[3], 1e5);

  // Retention {every: 4}: trials 0, 4, ..., 20.
  EXPECT_EQ(f.OpenGroup("/trajectories").GroupNames(),
            (std::vector<std::string>{"000000", "000004", "000008", "000012", "000016", "000020"}));
  const h5::Group t = f.OpenGroup("/trajectories/000008");
  EXPECT_EQ(t.OpenDataset("altitude_m").Units(), "m");
  EXPECT_GT(t.OpenDataset("time_s").Rows(), 10u);
  EXPECT_EQ(t.OpenDataset("time_s").Rows(), t.OpenDataset("normal_load_g").Rows());
  EXPECT_TRUE(f.IsDataset("/cycles/trial_index"));
  EXPECT_EQ(f.OpenDataset("/cycles/trial_index").Rows(), 0u);  // open loop has no cycles
}

TEST(Runner, OneAndTwoThreadsGiveIdenticalStores) {
  ScratchDir dir("threads");
  const CampaignConfig c =
      LoadCampaign(WriteCampaign(dir, "c.yaml", CampaignText(40, "{every: 3}", "latin_hypercube")));
  RunCampaign(c, QuietRunOptions(dir / "one.h5", 1));
  RunCampaign(c, QuietRunOptions(dir / "two.h5", 2));
  ExpectSameStore(dir / "one.h5", dir / "two.h5");
}

TEST(Runner, TrialsOverrideAndWorstRetention) {
  ScratchDir dir("worst");
  const CampaignConfig c = LoadCampaign(
      WriteCampaign(dir, "c.yaml", CampaignText(100, "{worst: 3, metric: miss_distance_m}")));
  RunOptions o = QuietRunOptions(dir / "w.h5", 2);
  o.trials = 30;
  o.window = 4;  // a small window exercises the back-pressure path
  const RunResult r = RunCampaign(c, o);
  EXPECT_EQ(r.trials_planned, 30);
  const h5::File f = h5::File::Open(dir / "w.h5");
  EXPECT_EQ(f.GetAttribute<std::int64_t>("trials_planned"), 30);
  const auto miss = f.ReadDataset<double>("/trials/miss_distance_m");
  ASSERT_EQ(miss.size(), 30u);
  std::vector<std::size_t> order(miss.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return miss[a] > miss[b]; });
  std::vector<std::string> expected;
  for (int i = 0; i < 3; ++i)
    expected.push_back(fmt::format("{:06d}", order[static_cast<std::size_t>(i)]));
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(f.OpenGroup("/trajectories").GroupNames(), expected);
}

TEST(Runner, StoppedRunResumesToTheUninterruptedStore) {
  ScratchDir dir("resume");
  const std::string campaign = WriteCampaign(dir, "c.yaml", CampaignText(60, "all"));
  const CampaignConfig c = LoadCampaign(campaign);
  RunCampaign(c, QuietRunOptions(dir / "full.h5", 2));

  volatile std::sig_atomic_t stop = 0;
  RunOptions o = QuietRunOptions(dir / "part.h5", 2);
  o.stop = &stop;
  o.on_commit = [&stop](std::int64_t committed) {
    if (committed >= 17) stop = SIGINT;
  };
  const RunResult first = RunCampaign(c, o);
  EXPECT_TRUE(first.stopped);
  EXPECT_FALSE(first.complete);
  EXPECT_GE(first.trials_stored, 17);
  EXPECT_LT(first.trials_stored, 60);
  EXPECT_TRUE(std::filesystem::exists(dir / "part.h5.journal"));
  {
    const StoreInfo info = ReadStoreInfo(dir / "part.h5");
    EXPECT_FALSE(info.complete);
    EXPECT_EQ(info.trials_stored, first.trials_stored);
  }

  RunOptions again = QuietRunOptions(dir / "part.h5", 1);
  again.resume = true;
  const RunResult second = RunCampaign(c, again);
  EXPECT_TRUE(second.complete);
  EXPECT_EQ(second.trials_flown, 60 - first.trials_stored);
  ExpectSameStore(dir / "full.h5", dir / "part.h5");

  // A second resume has nothing to do.
  EXPECT_TRUE(RunCampaign(c, again).nothing_to_do);
}

TEST(Runner, ResumeRefusesAChangedCampaign) {
  ScratchDir dir("changed");
  const CampaignConfig c = LoadCampaign(WriteCampaign(dir, "c.yaml", CampaignText(30)));
  volatile std::sig_atomic_t stop = 0;
  RunOptions o = QuietRunOptions(dir / "s.h5", 1);
  o.stop = &stop;
  o.on_commit = [&stop](std::int64_t committed) {
    if (committed >= 5) stop = SIGTERM;
  };
  RunCampaign(c, o);
  const CampaignConfig changed = LoadCampaign(
      WriteCampaign(dir, "c.yaml", CampaignText(30, "{every: 4}", "pseudo_random", 8)));
  RunOptions again = QuietRunOptions(dir / "s.h5", 1);
  again.resume = true;
  EXPECT_THROW(RunCampaign(changed, again), InputError);
  again.trials = 31;
  EXPECT_THROW(RunCampaign(c, again), InputError);
  // The refused resumes changed nothing: the original resumes fine.
  again.trials.reset();
  EXPECT_TRUE(RunCampaign(c, again).complete);
}

TEST(Runner, BadOutputPathWritesNothing) {
  ScratchDir dir("badout");
  const CampaignConfig c = LoadCampaign(WriteCampaign(dir, "c.yaml", CampaignText(5)));
  EXPECT_THROW(RunCampaign(c, QuietRunOptions(dir / "missing/s.h5", 1)), InputError);
  RunOptions o = QuietRunOptions(dir / "s.h5", 1);
  o.resume = true;  // nothing to resume
  EXPECT_THROW(RunCampaign(c, o), InputError);
  EXPECT_FALSE(std::filesystem::exists(dir / "s.h5"));
  EXPECT_FALSE(std::filesystem::exists(dir / "s.h5.journal"));
}

TEST(Journal, RecordsRoundTripAndTornTailsAreIgnored) {
  ScratchDir dir("journal");
  TrialRecord r;
  r.trial_index = 0;
  r.status = 3;
  r.failure_reason = "boom";
  r.values.assign(TrialDoubleColumns().size(), 0.25);
  r.inputs = {1.5, -2.0};
  guidance::CycleRecord cyc;
  cyc.cycle = 4;
  cyc.tracking_status = "optimal";
  cyc.fallback = true;
  r.cycles.push_back(cyc);
  plant::Trajectory t;
  t.time_s = {0, 1};
  t.altitude_m = {2, 3};
  for (auto* v : {&t.longitude_deg, &t.latitude_deg, &t.speed_m_s, &t.flight_path_deg,
                  &t.heading_deg, &t.bank_deg, &t.bank_rate_deg_s, &t.heat_rate_W_m2,
                  &t.dynamic_pressure_Pa, &t.normal_load_g}) {
    *v = {0.5, 0.75};
  }
  r.trajectory = t;
  const std::string path = dir / "j";
  {
    JournalWriter w(path, JournalHeader{9, 2, "now", "cfg", "mis", {}});
    w.Write(FrameRecord(RecordKind::kTrial, EncodeRecord(r)));
    TrialRecord r1 = r;
    r1.trial_index = 1;
    const std::string framed = FrameRecord(RecordKind::kTrial, EncodeRecord(r1));
    w.Write(framed.substr(0, framed.size() - 3));  // a torn write
  }
  JournalReader reader(path);
  EXPECT_EQ(reader.header().seed, 9u);
  EXPECT_EQ(reader.header().config_yaml, "cfg");
  const auto first = reader.Next();
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(CompareRecords(*first, r), "");
  EXPECT_EQ(first->failure_reason, "boom");
  ASSERT_TRUE(first->trajectory.has_value());
  EXPECT_EQ(first->trajectory->altitude_m, t.altitude_m);
  EXPECT_FALSE(reader.Next().has_value());
  const std::uint64_t valid = reader.valid_bytes();
  EXPECT_LT(valid, std::filesystem::file_size(path));
}

TEST(WorstSetTest, KeepsTheNWorstWhateverTheOrder) {
  WorstSet larger(2, true);
  for (int i = 0; i < 6; ++i) larger.Offer(static_cast<double>((i * 7) % 6), i);
  // values: 0,1,2,3,4,5 at indices 0,1,2,3,4,5 permuted: (i*7)%6 = i
  EXPECT_EQ(larger.members(), (std::set<std::int64_t>{4, 5}));
  WorstSet smaller(2, false);
  for (int i = 0; i < 6; ++i) smaller.Offer(static_cast<double>(i), i);
  EXPECT_EQ(smaller.members(), (std::set<std::int64_t>{0, 1}));
  WorstSet nan(1, true);
  nan.Offer(5.0, 0);
  nan.Offer(std::nan(""), 1);
  nan.Offer(9.0, 2);
  EXPECT_EQ(nan.members(), (std::set<std::int64_t>{1}));
}

}  // namespace
}  // namespace corridor::montecarlo
