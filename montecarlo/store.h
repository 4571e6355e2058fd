#pragma once
// The campaign store (docs/store-schema.md): writing it from the journal,
// and reading back what a resume or a rerun needs.
//
// Crash safety: the store file is never modified in place. Each checkpoint
// writes a complete new store from the journal into a temporary file beside
// the destination, fsyncs it, and renames it over the destination (rename(2)
// is atomic), then fsyncs the directory. So at every moment the path holds
// either nothing (before the first checkpoint, which the runner takes before
// any trial is flown) or a complete, consistent HDF5 file; a process killed
// at any point, even during a checkpoint, leaves the previous store intact
// (and at most a stray temporary file `.NAME.tmp-PID` beside it, which a
// later run does not remove: its name carries the dead process's id). Trials
// committed to the journal after the last checkpoint are folded into the
// store by `corridor run --resume`.

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "montecarlo/campaign.h"
#include "montecarlo/journal.h"
#include "montecarlo/nominal.h"

namespace corridor::montecarlo {

// The `n` worst trials by a metric, updated one trial at a time in
// trial_index order. "Worse" is a larger value when `larger_is_worse`, a
// smaller one otherwise; NaN is worse than everything; between equal values
// the lower trial index is worse. The result depends only on the trials
// offered, not on the order of equal-metric offers.
class WorstSet {
 public:
  WorstSet(std::size_t n, bool larger_is_worse) : n_(n), larger_is_worse_(larger_is_worse) {}
  // Offers a trial; returns true when it is (for now) among the n worst.
  bool Offer(double metric, std::int64_t trial_index);
  bool Contains(std::int64_t trial_index) const { return members_.count(trial_index) != 0; }
  const std::set<std::int64_t>& members() const { return members_; }

 private:
  std::size_t n_;
  bool larger_is_worse_;
  std::set<std::pair<double, std::int64_t>> ranked_;  // (key, -index), least worse first
  std::set<std::int64_t> members_;
};

struct StoreWriteStats {
  std::int64_t trials = 0;        // rows in /trials
  std::int64_t failed = 0;        // rows with a non-zero status
  std::int64_t trajectories = 0;  // groups under /trajectories
  double seconds = 0.0;           // time taken to write the store
};

// Writes the store for every trial in the journal to `out_path` (temporary
// file, fsync, atomic rename, directory fsync). `config` supplies the input
// names, the retention policy, the guidance mode and the mission's limits
// and target; the journal header supplies the seed, the planned count, the
// creation time and the configuration texts. `complete` is stored as the
// `complete` attribute. Throws h5::Error or std::runtime_error on I/O failure.
// `nominal`, when given, is written as the group /nominal (a trajectory,
// with its `source` attribute).
StoreWriteStats WriteStoreFromJournal(const std::string& journal_path, const CampaignConfig& config,
                                      const std::string& out_path, bool complete,
                                      const NominalTrajectory* nominal = nullptr);

// Root attributes of a store that resume and rerun need.
struct StoreInfo {
  std::string config_yaml;
  std::string mission_yaml;
  // Copies of the mission's data files (the group /mission_files,
  // core/io/mission_files.h; empty for a store written before it existed).
  std::map<std::string, std::string> mission_files;
  std::string guidance;
  // The campaign file's folder at `run` (CampaignConfig::base_dir), against
  // which rerun resolves the campaign's relative paths; empty for a store
  // written before the attribute existed.
  std::string campaign_dir;
  std::string created_utc;
  std::uint64_t seed = 0;
  std::int64_t trials_planned = 0;
  std::int64_t trials_stored = 0;
  bool complete = false;
};
// Throws InputError when `path` is not a Corridor campaign store.
StoreInfo ReadStoreInfo(const std::string& path);

// The stored row (with its trajectory when one is stored, and its cycles) of
// trial `trial_index`, or nothing when the store has no row for it.
std::optional<TrialRecord> ReadStoredTrial(const std::string& path, std::int64_t trial_index);

// The journal that belongs to a store.
std::string JournalPath(const std::string& store_path);

}  // namespace corridor::montecarlo
