#include "montecarlo/store.h"

#include <gtest/gtest.h>

#include <algorithm>

#include <string>
#include <vector>

#include "core/common/error.h"
#include "core/h5/h5.h"
#include "montecarlo/journal.h"
#include "tests/montecarlo/record_samples.h"
#include "tests/montecarlo/test_util.h"

namespace corridor::montecarlo {
namespace {

using testing::CampaignText;
using testing::ExpectSameRecord;
using testing::SampleRecord;
using testing::ScratchDir;
using testing::WriteCampaign;

// Three records (trial 1 with a trajectory) committed to a journal and
// written as a store, with the campaign they belong to.
struct StoredCampaign {
  explicit StoredCampaign(const std::string& name) : dir(name) {
    config = LoadCampaign(WriteCampaign(dir, "c.yaml", CampaignText(3, "all")));
    records = {SampleRecord(0, 2, false), SampleRecord(1, 0, true), SampleRecord(2, 3, false)};
    JournalWriter journal(
        JournalPath(store),
        JournalHeader{7, 3, "2026-12-17T00:00:00Z", config.text, "mission text", {}});
    for (const TrialRecord& r : records) {
      journal.Write(FrameRecord(RecordKind::kTrial, EncodeRecord(r)));
    }
    stats = WriteStoreFromJournal(JournalPath(store), config, store, true);
  }
  ScratchDir dir;
  std::string store = dir / "store.h5";
  CampaignConfig config;
  std::vector<TrialRecord> records;
  StoreWriteStats stats;
};

TEST(Store, ReadsBackEveryFieldOfEveryTrial) {
  const StoredCampaign c("store-read-back");
  EXPECT_EQ(c.stats.trials, 3);
  EXPECT_EQ(c.stats.failed, 2);  // statuses 0, 1, 2
  EXPECT_EQ(c.stats.trajectories, 1);
  for (const TrialRecord& r : c.records) {
    const std::optional<TrialRecord> back = ReadStoredTrial(c.store, r.trial_index);
    ASSERT_TRUE(back.has_value()) << r.trial_index;
    ExpectSameRecord(*back, r);
  }
  EXPECT_FALSE(ReadStoredTrial(c.store, 3).has_value());
}

// The columns as the schema names them, read through the HDF5 layer directly
// (not the store reader): each holds the records' values, with its units.
TEST(Store, WritesEachTableFieldAsANamedColumnWithItsUnits) {
  const StoredCampaign c("store-columns");
  const h5::File file = h5::File::Open(c.store);
  EXPECT_EQ(file.ReadDataset<std::int64_t>("/trials/trial_index"),
            (std::vector<std::int64_t>{0, 1, 2}));
  EXPECT_EQ(file.ReadDataset<std::int32_t>("/trials/status"), (std::vector<std::int32_t>{0, 1, 2}));
  EXPECT_EQ(file.ReadDataset<std::string>("/trials/failure_reason"),
            (std::vector<std::string>{"", "reason of trial 1", "reason of trial 2"}));
  EXPECT_EQ(file.ReadDataset<std::int32_t>("/trials/solver_calls"),
            (std::vector<std::int32_t>{3, 5, 7}));
  EXPECT_EQ(file.ReadDataset<std::int32_t>("/trials/solver_failures"),
            (std::vector<std::int32_t>{0, 1, 2}));
  const h5::Dataset final_time = file.OpenDataset("/trials/final_time_s");
  EXPECT_EQ(final_time.Read<double>(), (std::vector<double>{0.25, 1000.25, 2000.25}));
  EXPECT_EQ(final_time.Units(), "s");
  EXPECT_EQ(file.OpenDataset("/trials/peak_heat_rate_W_m2").Units(), "W/m^2");
  // SampleRecord's value of column i is 1000 index + i + 0.25.
  const auto& columns = TrialDoubleColumns();
  const auto wall = static_cast<double>(
      std::find_if(columns.begin(), columns.end(),
                   [](const DoubleColumn& col) { return std::string(col.name) == "wall_time_s"; }) -
      columns.begin());
  EXPECT_EQ(file.OpenDataset("/trials/wall_time_s").Read<double>(),
            (std::vector<double>{wall + 0.25, wall + 1000.25, wall + 2000.25}));
  EXPECT_EQ(file.OpenDataset("/trials/inputs/initial_altitude_m").Units(), "m");

  // Five cycles: two of trial 0, three of trial 2.
  EXPECT_EQ(file.ReadDataset<std::int64_t>("/cycles/trial_index"),
            (std::vector<std::int64_t>{0, 0, 2, 2, 2}));
  EXPECT_EQ(file.ReadDataset<std::int32_t>("/cycles/cycle"),
            (std::vector<std::int32_t>{0, 1, 0, 1, 2}));
  EXPECT_EQ(file.ReadDataset<std::uint8_t>("/cycles/fallback"),
            (std::vector<std::uint8_t>{0, 1, 0, 1, 0}));
  EXPECT_EQ(file.ReadDataset<std::string>("/cycles/reference_status"),
            (std::vector<std::string>{"", "elastic_optimal", "", "elastic_optimal", ""}));
  EXPECT_EQ(file.OpenDataset("/cycles/time_s").Units(), "s");
  std::vector<double> tracking_s;
  for (const int k : {0, 1, 0, 1, 2})
    tracking_s.push_back(testing::SampleCycle(k).tracking_solve_s);
  EXPECT_EQ(file.OpenDataset("/cycles/tracking_solve_s").Read<double>(), tracking_s);

  for (const auto& f : TrialFields()) {
    EXPECT_TRUE(file.IsDataset(std::string("/trials/") + f.name)) << f.name;
  }
  for (const auto& col : TrialDoubleColumns()) {
    const h5::Dataset d = file.OpenDataset(std::string("/trials/") + col.name);
    EXPECT_EQ(d.Units(), col.units) << col.name;
    EXPECT_EQ(d.Rows(), 3u) << col.name;
  }
  for (const auto& f : CycleFields()) {
    const h5::Dataset d = file.OpenDataset(std::string("/cycles/") + f.name);
    EXPECT_EQ(d.Rows(), 5u) << f.name;
  }
  EXPECT_TRUE(file.IsGroup("/trajectories/000001"));
  EXPECT_FALSE(file.IsGroup("/trajectories/000000"));
  EXPECT_EQ(file.OpenDataset("/trajectories/000001/altitude_m").Read<double>(),
            (std::vector<double>{100.5, 110.5, 120.5}));
}

// The JSON of a cycle read back from the store equals that of the cycle the
// journal committed: encoder, decoder, store and JSON agree.
TEST(Store, CycleJsonOfTheStoredCyclesEqualsTheOriginals) {
  const StoredCampaign c("store-json");
  const std::optional<TrialRecord> back = ReadStoredTrial(c.store, 2);
  ASSERT_TRUE(back.has_value());
  ASSERT_EQ(back->cycles.size(), 3u);
  for (std::size_t k = 0; k < back->cycles.size(); ++k) {
    EXPECT_EQ(CycleJson(back->cycles[k]), CycleJson(c.records[2].cycles[k])) << k;
  }
}

TEST(Store, InfoHoldsTheJournalHeaderAndCounts) {
  const StoredCampaign c("store-info");
  const StoreInfo info = ReadStoreInfo(c.store);
  EXPECT_EQ(info.seed, 7u);
  EXPECT_EQ(info.trials_planned, 3);
  EXPECT_EQ(info.trials_stored, 3);
  EXPECT_TRUE(info.complete);
  EXPECT_EQ(info.created_utc, "2026-12-17T00:00:00Z");
  EXPECT_EQ(info.mission_yaml, "mission text");
  EXPECT_EQ(info.config_yaml, c.config.text);
  EXPECT_EQ(info.guidance, "open-loop");
}

}  // namespace
}  // namespace corridor::montecarlo
