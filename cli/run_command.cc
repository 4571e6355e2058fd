// corridor run: fly a Monte Carlo campaign into an HDF5 store.
#include <fmt/format.h>

#include <csignal>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include "cli/commands.h"
#include "core/common/error.h"
#include "core/h5/h5.h"
#include "montecarlo/campaign.h"
#include "montecarlo/journal.h"
#include "montecarlo/mpi_runner.h"
#include "montecarlo/runner.h"
#include "montecarlo/store.h"
#include "reports/criteria.h"
#include "reports/sequential.h"

namespace corridor::cli {
namespace {

// The signal that asked the run to stop (0: none). A second signal of either
// kind ends the process at once (the default action); the store stays
// readable and --resume recovers every committed trial.
volatile std::sig_atomic_t g_stop_signal = 0;

extern "C" void OnStopSignal(int signal_number) {
  g_stop_signal = signal_number;
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
}

struct RunArgs {
  std::string campaign_path;
  std::optional<long long> trials;
  long long threads = 0;
  std::string out_path;
  bool resume = false;
  double checkpoint_s = 10.0;
  bool quiet = false;
  std::string stop_when_decided;  // a criteria file; empty: run to the planned count
};

// Whether `constraint` (heat_rate, dynamic_pressure, normal_load or all) held
// in a trial, by the rule of reports/report.h: the trial did not fail and
// its margin is >= 0 (NaN does not hold).
bool Held(const montecarlo::TrialRecord& record, const std::string& constraint) {
  if (record.status != 0) return false;
  if (constraint == "all") {
    return Held(record, "heat_rate") && Held(record, "dynamic_pressure") &&
           Held(record, "normal_load");
  }
  return record.Value("margin_" + constraint) >= 0.0;
}

// Records the sequential stopping rule and where it stopped in the store's
// root attributes (docs/store-schema.md).
void RecordStop(const std::string& store_path, const std::string& criteria_path,
                const reports::SequentialStop& stop) {
  h5::File file = h5::File::Open(store_path, h5::OpenMode::kReadWrite);
  file.SetAttribute("stop_rule", stop.Rule());
  file.SetAttribute("stop_criteria_file", criteria_path);
  file.SetAttribute("stop_decision", stop.Verdict());
  file.SetAttribute("stop_decided_at_trials", static_cast<std::int64_t>(stop.decided_at()));
  std::string decisions;
  for (const reports::SequentialCriterion& c : stop.criteria()) {
    decisions += fmt::format("{}{}: {} at {} trials", decisions.empty() ? "" : "; ", c.name(),
                             reports::ToString(c.decision()), c.decided_at());
  }
  file.SetAttribute("stop_criteria_decisions", decisions);
  file.Close();
}

int RunRun(const RunArgs& args) {
  const montecarlo::CampaignConfig config = montecarlo::LoadCampaign(args.campaign_path);
  if (!(args.checkpoint_s >= 0.0)) {
    throw InputError("command line", 0, "--checkpoint-s", "a non-negative number of seconds");
  }
  montecarlo::RunOptions options;
  options.out_path = args.out_path;
  if (options.out_path.empty()) {
    // Default: <campaign file name>.h5 in the current directory.
    options.out_path = std::filesystem::path(args.campaign_path).stem().string() + ".h5";
  }
  options.resume = args.resume;
  if (args.threads < 0 || args.threads > montecarlo::kMaxThreads) {
    throw InputError("command line", 0, "--threads",
                     fmt::format("expected a thread count in [1, {}] (or 0 for every core), got {}",
                                 montecarlo::kMaxThreads, args.threads));
  }
  options.threads = static_cast<int>(args.threads);
  if (args.trials) options.trials = *args.trials;
  options.checkpoint_interval_s = args.checkpoint_s;
  options.progress = !args.quiet;
  options.stop = &g_stop_signal;
  std::optional<reports::SequentialStop> sequential;
  if (!args.stop_when_decided.empty()) {
    sequential.emplace(reports::LoadCriteria(args.stop_when_decided));
    auto add = [&sequential](const montecarlo::TrialRecord& record) {
      return sequential->Add(
          [&record](const std::string& constraint) { return Held(record, constraint); });
    };
    // The rule must see every trial from the first, in trial order: on a
    // resume the trials an earlier run committed are replayed from the
    // journal (commit order is trial order) before any new one. A missing or
    // foreign journal is left to the runner, which refuses it.
    const std::string journal = montecarlo::JournalPath(options.out_path);
    if (args.resume && std::filesystem::exists(journal)) {
      montecarlo::JournalReader reader(journal);
      while (const std::optional<montecarlo::TrialRecord> record = reader.Next()) {
        if (add(*record)) break;
      }
    }
    // Once decided (by the replay, too) the next commit stops the run.
    options.stop_after_commit = [&sequential, add](const montecarlo::TrialRecord& record) {
      return sequential->decided() || add(record);
    };
  }

  g_stop_signal = 0;
  std::signal(SIGINT, OnStopSignal);
  std::signal(SIGTERM, OnStopSignal);
  const montecarlo::DistributedResult r = montecarlo::RunDistributed(config, options);
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  if (!r.report) return r.exit_code_hint;  // an MPI rank other than 0

  if (r.result.nothing_to_do) {
    std::cout << fmt::format("campaign complete already: {} of {} trials stored in {}\n",
                             r.result.trials_stored, r.result.trials_planned, options.out_path);
    return kExitOk;
  }
  std::cout << fmt::format("store            {}\n", options.out_path);
  std::cout << fmt::format("trials           {} of {} stored ({} flown now, {} failed)\n",
                           r.result.trials_stored, r.result.trials_planned, r.result.trials_flown,
                           r.result.failed);
  std::cout << fmt::format("wall time        {:.2f} s on {} thread(s) x {} rank(s)\n",
                           r.result.wall_time_s, r.result.threads, r.ranks);
  if (sequential) {
    RecordStop(options.out_path, args.stop_when_decided, *sequential);
    std::cout << fmt::format(
        "sequential stop  {} after {} trials ({})\n",
        sequential->decided() ? "gate decided: " + sequential->Verdict()
                              : std::string("not decided"),
        sequential->decided() ? sequential->decided_at() : sequential->trials(),
        args.stop_when_decided);
    if (sequential->decided() && g_stop_signal == 0) return kExitOk;
  }
  if (r.result.complete) {
    // Never report success for a store that lacks trials that were flown.
    if (r.result.trials_stored == r.result.trials_planned) return kExitOk;
    std::cerr << fmt::format("corridor: run-time failure: the store '{}' holds {} of {} trials\n",
                             options.out_path, r.result.trials_stored, r.result.trials_planned);
    return kExitRuntimeFailure;
  }
  const int signal_number = g_stop_signal;
  std::cout << fmt::format(
      "stopped          {}; continue with: corridor run {} --out {} --resume\n",
      signal_number == SIGTERM ? "by SIGTERM" : "by SIGINT", args.campaign_path, options.out_path);
  return signal_number == SIGTERM ? 128 + SIGTERM : 128 + SIGINT;
}

}  // namespace

void RegisterRun(CLI::App& app, Action& action) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* cmd = app.add_subcommand(
      "run", "Run a Monte Carlo campaign (parallel trials) into a crash-safe HDF5 store");
  cmd->add_option("campaign", args->campaign_path, "Campaign file (YAML)")->required();
  cmd->add_option("--trials", args->trials, "Number of trials (overrides the campaign's)");
  cmd->add_option("--threads", args->threads, "Worker threads (default: every core)");
  cmd->add_option("--out", args->out_path,
                  "The HDF5 store (default: <campaign name>.h5 in the current directory)");
  cmd->add_flag("--resume", args->resume,
                "Continue the stopped campaign stored at --out (same campaign file)");
  cmd->add_option("--checkpoint-s", args->checkpoint_s,
                  "Least seconds between two store checkpoints (default 10)");
  cmd->add_flag("--quiet", args->quiet, "No progress on stderr");
  cmd->add_option("--stop-when-decided", args->stop_when_decided,
                  "Stop as soon as the probability criteria of this criteria file (as for "
                  "`corridor check`) are decided by a confidence sequence (docs/reports.md)");
  cmd->callback([args, &action]() { action = [args]() { return RunRun(*args); }; });
}

}  // namespace corridor::cli
