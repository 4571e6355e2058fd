#include "montecarlo/rerun.h"

#include <fmt/format.h>

#include <cstring>
#include <type_traits>
#include <variant>

#include "core/common/error.h"
#include "core/h5/error.h"
#include "montecarlo/record.h"
#include "montecarlo/store.h"

namespace corridor::montecarlo {
namespace {

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Whether two cycle records agree in every field of CycleFields() that is
// not a timing, doubles to the bit.
bool SameCycle(const guidance::CycleRecord& x, const guidance::CycleRecord& y) {
  for (const RecordField<guidance::CycleRecord>& f : CycleFields()) {
    if (f.timing) continue;
    bool same = true;
    std::visit(
        [&](auto member) {
          if constexpr (std::is_same_v<std::remove_cvref_t<decltype(x.*member)>, double>) {
            same = SameBits(x.*member, y.*member);
          } else {
            same = x.*member == y.*member;
          }
        },
        f.member);
    if (!same) return false;
  }
  return true;
}

std::string CompareVectors(const std::vector<double>& a, const std::vector<double>& b,
                           const std::string& what) {
  if (a.size() != b.size()) return fmt::format("{} (length {} vs {})", what, a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!SameBits(a[i], b[i])) return fmt::format("{}[{}] ({} vs {})", what, i, a[i], b[i]);
  }
  return "";
}

// Runs `read` on the store at `path`; a store HDF5 cannot read, or whose
// datasets disagree in length, is bad input (InputError), not a run-time
// failure.
template <typename Read>
auto ReadingStore(const std::string& path, Read&& read) {
  try {
    return read();
  } catch (const InputError&) {
    throw;
  } catch (const h5::Error& e) {
    throw InputError(path, 0, e.object_path().empty() ? "/" : e.object_path(),
                     fmt::format("expected a readable campaign store ({})", e.what()));
  } catch (const ApiError& e) {
    // A row index past a dataset's end: the store's datasets disagree.
    throw InputError(path, 0, "",
                     fmt::format("expected a campaign store whose datasets have the rows its "
                                 "/trials/trial_index lists ({})",
                                 e.what()));
  } catch (const std::out_of_range& e) {
    throw InputError(path, 0, "",
                     fmt::format("expected a campaign store whose datasets have the rows its "
                                 "/trials/trial_index and /cycles/trial_index list ({})",
                                 e.what()));
  }
}

}  // namespace

StoreInfo ReadRerunStoreInfo(const std::string& path) {
  return ReadingStore(path, [&]() { return ReadStoreInfo(path); });
}

std::optional<TrialRecord> ReadRerunStoredTrial(const std::string& path, std::int64_t trial_index) {
  return ReadingStore(path, [&]() { return ReadStoredTrial(path, trial_index); });
}

std::string CompareRecords(const TrialRecord& a, const TrialRecord& b) {
  if (a.trial_index != b.trial_index) return "trial_index";
  if (a.status != b.status) return fmt::format("status ({} vs {})", a.status, b.status);
  if (a.failure_reason != b.failure_reason) return "failure_reason";
  const auto& cols = TrialDoubleColumns();
  if (a.values.size() != cols.size() || b.values.size() != cols.size()) return "column count";
  for (std::size_t i = 0; i < cols.size(); ++i) {
    if (TrialRecord::IsTimingColumn(cols[i].name)) continue;
    if (!SameBits(a.values[i], b.values[i])) {
      return fmt::format("{} ({} vs {})", cols[i].name, a.values[i], b.values[i]);
    }
  }
  if (a.solver_calls != b.solver_calls) return "solver_calls";
  if (a.solver_failures != b.solver_failures) return "solver_failures";
  if (std::string d = CompareVectors(a.inputs, b.inputs, "inputs"); !d.empty()) return d;
  if (a.cycles.size() != b.cycles.size()) return "cycle count";
  for (std::size_t i = 0; i < a.cycles.size(); ++i) {
    const guidance::CycleRecord& x = a.cycles[i];
    const guidance::CycleRecord& y = b.cycles[i];
    if (!SameCycle(x, y)) {
      return fmt::format("cycles[{}]", i);
    }
  }
  if (a.trajectory && b.trajectory) {
    const auto ca = a.trajectory->Columns();
    const auto cb = b.trajectory->Columns();
    for (std::size_t i = 0; i < ca.size(); ++i) {
      if (std::string d =
              CompareVectors(*ca[i].values, *cb[i].values, std::string("trajectory.") + ca[i].name);
          !d.empty()) {
        return d;
      }
    }
  }
  return "";
}

RerunResult RerunTrial(const std::string& store_path, std::int64_t trial_index) {
  const StoreInfo info = ReadRerunStoreInfo(store_path);
  if (trial_index < 0 || trial_index >= info.trials_planned) {
    throw InputError(
        "command line", 0, "--trial",
        fmt::format("a trial index in [0, {}) for '{}'", info.trials_planned, store_path));
  }
  // Relative paths in the campaign resolve as at `run`: against the campaign
  // file's folder the store records (a store without the record: the
  // current directory).
  const std::string base_dir = info.campaign_dir.empty() ? "." : info.campaign_dir;
  RerunResult r{ParseCampaign(info.config_yaml, store_path + ":config_yaml", base_dir,
                              info.mission_yaml, info.mission_files),
                info.seed,
                info.trials_planned,
                {},
                {},
                std::nullopt,
                false,
                ""};
  // The stored seed is authoritative (it equals the configuration's).
  r.config.seed = info.seed;
  const std::unique_ptr<guidance::Guidance> g = MakeGuidance(r.config, r.config.mission);
  r.flown = FlyTrial(r.config, *g, trial_index, info.trials_planned);
  guidance::TrialOutcome copy = r.flown.outcome;
  r.record = MakeRecord(trial_index, r.flown.inputs, std::move(copy), true);
  r.stored = ReadRerunStoredTrial(store_path, trial_index);
  if (!r.stored) {
    r.mismatch = "the store has no row for this trial";
  } else {
    r.mismatch = CompareRecords(r.record, *r.stored);
    r.reproduced = r.mismatch.empty();
  }
  return r;
}

}  // namespace corridor::montecarlo
