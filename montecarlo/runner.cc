#include "montecarlo/runner.h"

#include <tbb/parallel_pipeline.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <chrono>
#include <ctime>
#include <limits>
#include <optional>

#include "core/common/error.h"
#include "montecarlo/nominal.h"
#include "montecarlo/writer.h"

namespace corridor::montecarlo {

FlownTrial FlyTrial(const CampaignConfig& config, const guidance::Guidance& guidance,
                    std::int64_t trial_index, std::int64_t trials_planned) {
  FlownTrial f;
  const std::vector<std::string> names = config.dispersions.InputNames();
  f.inputs.assign(names.size(), std::numeric_limits<double>::quiet_NaN());
  const auto start = std::chrono::steady_clock::now();
  try {
    const dispersions::TrialInputs inputs =
        config.dispersions.Sample(config.seed, static_cast<std::uint64_t>(trial_index),
                                  static_cast<std::uint64_t>(trials_planned));
    for (std::size_t i = 0; i < names.size(); ++i) f.inputs[i] = inputs.values.at(names[i]);
    const guidance::TrialSetup setup = MakeTrialSetup(config, inputs);
    f.outcome = guidance.Fly(setup);
  } catch (const std::exception& e) {
    f.outcome = guidance::TrialOutcome{};
    f.outcome.status = guidance::TrialStatus::kException;
    f.outcome.failure_reason = e.what();
    f.outcome.wall_time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  return f;
}

int ThreadCount(const RunOptions& options) {
  return options.threads > 0 ? options.threads : tbb::this_task_arena::max_concurrency();
}

std::size_t WindowOf(const RunOptions& options, int threads) {
  return options.window > 0 ? options.window
                            : std::max<std::size_t>(64, 16 * static_cast<std::size_t>(threads));
}

RunResult RunCampaign(const CampaignConfig& config, const RunOptions& options) {
  RunPlan plan = CampaignWriter::Plan(config, options);
  if (plan.nothing_to_do) {
    RunResult r;
    r.trials_planned = plan.header.trials_planned;
    r.trials_stored = plan.stored_when_complete;
    r.complete = true;
    r.nothing_to_do = true;
    return r;
  }
  // Validates the guidance settings before any file is touched.
  const std::unique_ptr<guidance::Guidance> guidance = MakeGuidance(config, config.mission);
  const int threads = ThreadCount(options);
  const std::size_t window = WindowOf(options, threads);

  // From here on files are written.
  CampaignWriter writer(config, options, std::move(plan));
  writer.SetNominal(NominalOf(config, *guidance));
  const std::int64_t planned = writer.planned();

  std::atomic<bool> stop_from_callback{false};
  auto stop_requested = [&options, &stop_from_callback]() {
    return stop_from_callback.load() || (options.stop != nullptr && *options.stop != 0);
  };

  // A token of the pipeline: a trial index and, once flown, its record. A
  // trial whose flight was skipped because a stop arrived first has no
  // record; nothing after it is committed (a resume flies it and the rest).
  struct Token {
    std::int64_t index = 0;
    std::optional<TrialRecord> record;
  };
  std::int64_t next_index = writer.committed();
  bool gap = false;  // a skipped trial was met: commit nothing more

  // Three stages with at most `window` trials alive at once: a serial source
  // hands out trial indices in order, the flights run in parallel, and a
  // serial in-order sink commits each trial to the journal, so commits happen
  // in trial_index order on one thread at a time (HDF5 and the journal are
  // never touched concurrently) whatever the order in which flights end.
  auto source = [&](tbb::flow_control& control) -> Token {
    if (next_index >= planned || stop_requested()) {
      control.stop();
      return Token{};
    }
    return Token{next_index++, std::nullopt};
  };
  auto fly = [&](Token token) -> Token {
    // A trial handed out but not yet started when a stop arrives is left for
    // a resume: it was never committed.
    if (stop_requested()) return token;
    FlownTrial f = FlyTrial(config, *guidance, token.index, planned);
    const bool keep = config.retention.MayRetain(token.index, f.outcome.status);
    token.record = MakeRecord(token.index, std::move(f.inputs), std::move(f.outcome), keep);
    return token;
  };
  auto commit = [&](Token token) {
    if (gap || !token.record) {
      gap = true;
      return;
    }
    if (options.stop_after_commit && !stop_from_callback.load() &&
        options.stop_after_commit(*token.record)) {
      stop_from_callback = true;
    }
    std::vector<TrialRecord> batch;
    batch.push_back(std::move(*token.record));
    writer.Commit(batch);
    writer.ShowProgress();
    writer.MaybeCheckpoint();
  };

  tbb::task_arena arena(threads);
  arena.execute([&]() {
    tbb::parallel_pipeline(
        window, tbb::make_filter<void, Token>(tbb::filter_mode::serial_in_order, source) &
                    tbb::make_filter<Token, Token>(tbb::filter_mode::parallel, fly) &
                    tbb::make_filter<Token, void>(tbb::filter_mode::serial_in_order, commit));
  });

  RunResult result = writer.Finish(stop_requested());
  result.threads = threads;
  return result;
}

}  // namespace corridor::montecarlo
