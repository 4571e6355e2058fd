#include "montecarlo/writer.h"

#include <fmt/format.h>
#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <system_error>

#include "core/common/error.h"
#include "core/common/files.h"
#include "montecarlo/rerun.h"

namespace corridor::montecarlo {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

void CheckOutputPath(const std::string& out) {
  if (out.empty()) throw InputError("command line", 0, "--out", "an output store path");
  CheckWritableOutputPath(out, "--out");
}

// WriteStoreFromJournal with a failure (a full disk, say) that names the
// store first; the journal is left as it is, so --resume continues.
StoreWriteStats WriteStore(const std::string& journal_path, const CampaignConfig& config,
                           const std::string& out_path, bool complete,
                           const std::optional<NominalTrajectory>& nominal) {
  try {
    return WriteStoreFromJournal(journal_path, config, out_path, complete,
                                 nominal ? &*nominal : nullptr);
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format(
        "cannot write the store '{}' (the journal '{}' is kept: continue with --resume once the "
        "cause is fixed): {}",
        out_path, journal_path, e.what()));
  }
}

}  // namespace

std::string StoreLockPath(const std::string& store_path) { return store_path + ".lock"; }

RunPlan CampaignWriter::Plan(const CampaignConfig& config, const RunOptions& options) {
  if (options.threads < 0 || options.threads > kMaxThreads) {
    throw InputError("command line", 0, "--threads",
                     fmt::format("expected a thread count in [1, {}] (or 0 for every core), got {}",
                                 kMaxThreads, options.threads));
  }
  if (options.trials && (*options.trials < 1 || *options.trials > kMaxTrials)) {
    throw InputError(
        "command line", 0, "--trials",
        fmt::format("expected a number of trials in [1, {}], got {}", kMaxTrials, *options.trials));
  }
  CheckOutputPath(options.out_path);
  CheckOutputIsNotInput(
      options.out_path, "--out",
      {{config.source, "the campaign file"}, {config.mission.source, "the mission file"}});
  CheckOutputIsNotInput(
      JournalPath(options.out_path), "--out",
      {{config.source, "the campaign file"}, {config.mission.source, "the mission file"}});
  const std::string journal_path = JournalPath(options.out_path);
  std::error_code ec;
  RunPlan p;
  p.lock = std::make_shared<FileLock>(
      StoreLockPath(options.out_path),
      fmt::format("another 'corridor run' is writing the store '{}'", options.out_path));
  if (config.retention.mode == RetentionPolicy::Mode::kWorst) {
    p.worst.emplace(static_cast<std::size_t>(config.retention.worst),
                    LargerIsWorse(config.retention.metric));
  }
  if (!options.resume) {
    p.header.seed = config.seed;
    p.header.trials_planned = options.trials ? *options.trials : config.trials;
    p.header.created_utc = UtcNow();
    p.header.config_yaml = config.text;
    p.header.mission_yaml = config.mission.text;
    p.header.mission_files = config.mission.data_files;
    return p;
  }
  if (!fs::exists(journal_path, ec)) {
    if (fs::exists(options.out_path, ec)) {
      const StoreInfo info = ReadRerunStoreInfo(options.out_path);
      if (info.config_yaml != config.text) {
        throw InputError(config.source, 0, "",
                         "the campaign file differs from the configuration stored in '" +
                             options.out_path + "'; refusing to resume");
      }
      if (info.complete) {
        p.nothing_to_do = true;
        p.header.trials_planned = info.trials_planned;
        p.stored_when_complete = info.trials_stored;
        return p;
      }
    }
    throw InputError(
        "command line", 0, "--resume",
        fmt::format("no interrupted campaign to resume: '{}' does not exist", journal_path));
  }
  JournalReader reader(journal_path);
  p.header = reader.header();
  if (p.header.config_yaml != config.text) {
    throw InputError(config.source, 0, "",
                     "the campaign file differs from the configuration the stored campaign was "
                     "started with; refusing to resume (run without --resume to start afresh)");
  }
  if (p.header.mission_yaml != config.mission.text) {
    throw InputError(config.mission.source, 0, "",
                     "the mission file differs from the one the stored campaign was started "
                     "with; refusing to resume");
  }
  if (p.header.mission_files != config.mission.data_files) {
    throw InputError(config.mission.source, 0, "",
                     "a data file the mission names (a CSV table) differs from the one the "
                     "stored campaign was started with; refusing to resume");
  }
  if (options.trials && *options.trials != p.header.trials_planned) {
    throw InputError("command line", 0, "--trials",
                     fmt::format("the stored campaign plans {} trials; a resume cannot change "
                                 "that (got {})",
                                 p.header.trials_planned, *options.trials));
  }
  while (auto r = reader.Next()) {
    if (r->trial_index != p.committed) break;
    ++p.committed;
    if (r->status != 0) ++p.failed;
    if (p.worst) p.worst->Offer(r->Value(config.retention.metric), r->trial_index);
  }
  p.append_at = reader.valid_bytes();
  return p;
}

CampaignWriter::CampaignWriter(const CampaignConfig& config, const RunOptions& options,
                               RunPlan plan)
    : config_(config),
      options_(options),
      plan_(std::move(plan)),
      journal_path_(JournalPath(options.out_path)),
      start_(Clock::now()),
      tty_(::isatty(2) != 0) {
  if (options_.resume) {
    journal_.emplace(journal_path_, plan_.append_at);
  } else {
    std::error_code ec;
    fs::remove(journal_path_, ec);
    journal_.emplace(journal_path_, plan_.header);
  }
  store_ = WriteStore(journal_path_, config_, options_.out_path, false, nominal_);
  last_checkpoint_ = Clock::now();
  last_progress_ = last_checkpoint_;
}

void CampaignWriter::Commit(std::vector<TrialRecord>& batch) {
  if (batch.empty()) return;
  std::string bytes;
  std::int64_t expected = plan_.committed;
  for (TrialRecord& r : batch) {
    if (r.trial_index != expected++) {
      throw ApiError(fmt::format("CampaignWriter::Commit: trial {} out of order", r.trial_index));
    }
    if (plan_.worst && !plan_.worst->Offer(r.Value(config_.retention.metric), r.trial_index)) {
      r.trajectory.reset();
    }
    if (r.status != 0) ++plan_.failed;
    bytes += FrameRecord(RecordKind::kTrial, EncodeRecord(r));
  }
  journal_->Write(bytes);
  const auto n = static_cast<std::int64_t>(batch.size());
  plan_.committed += n;
  flown_ += n;
  if (options_.on_commit) options_.on_commit(plan_.committed);
}

void CampaignWriter::MaybeCheckpoint() {
  const double due_s = std::max(options_.checkpoint_interval_s, 10.0 * store_.seconds);
  if (Seconds(last_checkpoint_, Clock::now()) < due_s) return;
  journal_->Sync();
  store_ = WriteStore(journal_path_, config_, options_.out_path, false, nominal_);
  last_checkpoint_ = Clock::now();
}

void CampaignWriter::ShowProgress() {
  if (!options_.progress) return;
  const auto now = Clock::now();
  if (Seconds(last_progress_, now) < (tty_ ? 0.2 : 10.0)) return;
  last_progress_ = now;
  const double elapsed = Seconds(start_, now);
  const double rate = elapsed > 0 ? static_cast<double>(flown_) / elapsed : 0.0;
  const std::int64_t planned = plan_.header.trials_planned;
  const double left = static_cast<double>(planned - plan_.committed);
  const std::string eta = rate > 0 ? fmt::format("{:.0f} s", left / rate) : "?";
  const double fraction =
      planned > 0 ? static_cast<double>(plan_.committed) / static_cast<double>(planned) : 1.0;
  if (tty_) {
    const int width = 30;
    std::string bar(static_cast<std::size_t>(fraction * width), '#');
    bar.resize(width, '.');
    std::cerr << fmt::format("\r[{}] {}/{} {:.1f} trials/s ETA {} failures {}   ", bar,
                             plan_.committed, planned, rate, eta, plan_.failed);
  } else {
    std::cerr << fmt::format(
        "corridor run: {}/{} trials ({:.0f} %), {:.1f} trials/s, ETA {}, failures {}\n",
        plan_.committed, planned, 100.0 * fraction, rate, eta, plan_.failed);
  }
  std::cerr.flush();
}

RunResult CampaignWriter::Finish(bool stopped) {
  journal_->Sync();
  const std::int64_t planned = plan_.header.trials_planned;
  const bool complete = plan_.committed == planned;
  store_ = WriteStore(journal_path_, config_, options_.out_path, complete, nominal_);
  journal_.reset();
  if (store_.trials != plan_.committed) {
    throw std::runtime_error(fmt::format(
        "the store '{}' holds {} trials but {} were committed to its journal '{}'; the journal "
        "is kept: continue with --resume",
        options_.out_path, store_.trials, plan_.committed, journal_path_));
  }
  if (complete) {
    std::error_code ec;
    fs::remove(journal_path_, ec);
  }
  if (options_.progress) {
    last_progress_ = Clock::time_point{};
    ShowProgress();
    if (tty_) std::cerr << "\n";
  }
  RunResult r;
  r.trials_planned = planned;
  r.trials_stored = store_.trials;
  r.trials_flown = flown_;
  r.failed = store_.failed;
  r.complete = complete;
  r.stopped = !complete && stopped;
  r.wall_time_s = Seconds(start_, Clock::now());
  return r;
}

}  // namespace corridor::montecarlo
