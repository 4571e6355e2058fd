#pragma once
// Reproducing one trial of a stored campaign from the store alone.
//
// The campaign is rebuilt from the store's `config_yaml` and `mission_yaml`
// attributes and its copies of the mission's data files (/mission_files).
// Besides the store, only the files the campaign names (a plug-in library)
// are read from disk, resolved as `run` resolved them: against the campaign
// file's folder, which the store records as `campaign_dir`. Trial K is
// sampled from the stored seed and planned count, and flown again. Because
// a trial depends only on (seed, K), the result equals the stored row bit for
// bit in every non-timing column.

#include <cstdint>
#include <optional>
#include <string>

#include "montecarlo/campaign.h"
#include "montecarlo/record.h"
#include "montecarlo/runner.h"

namespace corridor::montecarlo {

struct RerunResult {
  CampaignConfig config;
  std::uint64_t seed = 0;
  std::int64_t trials_planned = 0;
  FlownTrial flown;                   // inputs and full outcome (trajectory included)
  TrialRecord record;                 // the flown trial as a store row (with trajectory)
  std::optional<TrialRecord> stored;  // the store's row for the trial, when it has one
  // Every non-timing column, input, cycle field and (when the store keeps it)
  // trajectory sample of `record` equals the stored row's, bit for bit.
  // False when the store has no row for the trial.
  bool reproduced = false;
  std::string mismatch;  // the first differing field, when not reproduced
};

// Throws InputError when `store_path` is not a readable campaign store (a
// truncated or corrupt file included) or `trial_index` is not in
// [0, trials_planned).
RerunResult RerunTrial(const std::string& store_path, std::int64_t trial_index);

// ReadStoreInfo and ReadStoredTrial as rerun reads them: any failure to read
// the store (an HDF5 error, a dataset shorter than /trials/trial_index says)
// is InputError naming the store.
StoreInfo ReadRerunStoreInfo(const std::string& path);
std::optional<TrialRecord> ReadRerunStoredTrial(const std::string& path, std::int64_t trial_index);

// Compares two records in every non-timing field, bitwise; the trajectory is
// compared only when both have one. Returns the first difference, or "".
std::string CompareRecords(const TrialRecord& a, const TrialRecord& b);

}  // namespace corridor::montecarlo
