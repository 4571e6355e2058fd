#pragma once
// The campaign runner: a oneTBB pipeline of three stages on `threads`
// threads. A serial source hands out trial indices in increasing order, the
// flights run in parallel, and a serial in-order sink commits each finished
// trial to the journal in trial_index order and checkpoints the HDF5 store
// (one stage at a time touches files, so HDF5 is never called concurrently).
//
// Reproducibility: trial k is set up only from DispersionSet::Sample(seed,
// k, trials_planned), so its inputs and outcome do not depend on the thread
// count, the order in which trials finish, or a resume.
//
// Memory: at most `window` trials are alive at once (handed out, flying or
// waiting for the sink), whatever the number of trials. Trajectories that
// the retention policy will not keep are dropped as soon as a trial ends
// ("worst n" keeps a bounded set of candidates).
//
// Stopping: when *stop becomes non-zero (a signal handler sets it), no new
// trial is handed out or started, trials in flight finish, everything contiguous is
// committed and a final store is written with complete = 0; the journal is
// kept so that --resume continues exactly where the run stopped.

#include <csignal>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "montecarlo/campaign.h"
#include "montecarlo/record.h"
#include "montecarlo/store.h"

namespace corridor::montecarlo {

// The largest worker thread count a run accepts (`run --threads`).
inline constexpr int kMaxThreads = 1024;

struct RunOptions {
  std::string out_path;                // the store; its journal is out_path + ".journal"
  bool resume = false;                 // continue the campaign stored at out_path
  int threads = 0;                     // worker threads, 0..kMaxThreads; 0 uses every core
  std::optional<std::int64_t> trials;  // overrides the campaign's `trials`
  // The least time between two store checkpoints; a checkpoint is also at
  // least ten times the previous one's duration after it
  // (CampaignWriter::MaybeCheckpoint).
  double checkpoint_interval_s = 10.0;
  bool progress = true;                              // progress on stderr
  const volatile std::sig_atomic_t* stop = nullptr;  // non-zero requests a clean stop
  // Called by the committing thread (the pipeline's sink, or MPI rank 0)
  // after each CampaignWriter::Commit with the number of trials committed so
  // far: after every trial in the threaded runner, after every round in the
  // MPI runner (tests use it to stop a run part way).
  std::function<void(std::int64_t committed)> on_commit;
  // Called by the committing thread with each trial just before it is
  // committed, in trial_index order (trials committed by an earlier run that
  // --resume continues are not passed). Returning true asks for a clean stop
  // exactly as *stop does; the trials of the batch being committed are still
  // committed. `corridor run --stop-when-decided` uses it.
  std::function<bool(const TrialRecord& record)> stop_after_commit;
  std::size_t window = 0;  // trials alive at once; 0 chooses WindowOf's default
};

// The number of trials alive at once for `threads` worker threads:
// options.window, or max(64, 16 x threads) when it is 0. The threaded runner
// bounds its pipeline with it and the MPI runner flies rounds of this many
// trials per rank.
std::size_t WindowOf(const RunOptions& options, int threads);

struct RunResult {
  std::int64_t trials_planned = 0;
  std::int64_t trials_stored = 0;  // rows in the store when the run ended
  std::int64_t trials_flown = 0;   // trials flown by this run (not counting resumed ones)
  std::int64_t failed = 0;         // stored rows with a non-zero status
  bool complete = false;           // every planned trial is stored
  bool stopped = false;            // stopped (*stop or stop_after_commit) before complete
  bool nothing_to_do = false;      // --resume of a campaign that was already complete
  double wall_time_s = 0.0;
  int threads = 0;
};

// Flies trial `trial_index` of a campaign of `trials_planned` trials: samples
// its inputs, builds its setup and flies it. Never throws: an exception
// (from sampling, setup or the guidance) becomes status kException with the
// message as failure reason, and inputs that could not be sampled are NaN.
struct FlownTrial {
  std::vector<double> inputs;  // DispersionSet::InputNames() order
  guidance::TrialOutcome outcome;
};
FlownTrial FlyTrial(const CampaignConfig& config, const guidance::Guidance& guidance,
                    std::int64_t trial_index, std::int64_t trials_planned);

// The worker thread count `options` asks for (every core when 0).
int ThreadCount(const RunOptions& options);

// Runs (or resumes) a campaign. Everything that can be wrong with the input
// (the campaign, the guidance settings, the output path, a resume that does
// not match the stored campaign) throws InputError before any file is
// created or changed.
RunResult RunCampaign(const CampaignConfig& config, const RunOptions& options);

}  // namespace corridor::montecarlo
