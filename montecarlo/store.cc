#include "montecarlo/store.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <system_error>

#include "core/common/error.h"
#include "core/h5/h5.h"
#include "corridor/version.h"

namespace corridor::montecarlo {
namespace {

namespace fs = std::filesystem;

constexpr std::size_t kBatchRows = 4096;

// Extendible 1-D columns filled in batches of kBatchRows rows.
template <h5::Element T>
class Column {
 public:
  Column(h5::Location& where, const std::string& path, const char* units) {
    h5::ExtendibleOptions o;
    o.chunk_rows = 1024;
    dataset_.emplace(where.CreateExtendible<T>(path, o));
    if (units != nullptr) dataset_->SetUnits(units);
  }
  void Push(T v) {
    buffer_.push_back(std::move(v));
    if (buffer_.size() >= kBatchRows) Flush();
  }
  void Flush() {
    if (buffer_.empty()) return;
    dataset_->Append(buffer_);
    buffer_.clear();
  }

 private:
  std::optional<h5::Dataset> dataset_;
  std::vector<T> buffer_;
};

void SyncPath(const std::string& path, bool directory) {
  const int fd = ::open(path.c_str(), (directory ? O_RDONLY | O_DIRECTORY : O_RDONLY) | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

std::string TrajectoryGroupName(std::int64_t trial_index) {
  return fmt::format("/trajectories/{:06d}", trial_index);
}

}  // namespace

bool WorstSet::Offer(double metric, std::int64_t trial_index) {
  if (n_ == 0) return false;
  double key = larger_is_worse_ ? metric : -metric;
  if (std::isnan(metric)) key = std::numeric_limits<double>::infinity();
  const std::pair<double, std::int64_t> entry{key, -trial_index};
  if (ranked_.size() < n_) {
    ranked_.insert(entry);
    members_.insert(trial_index);
    return true;
  }
  if (!(*ranked_.begin() < entry)) return false;
  members_.erase(-ranked_.begin()->second);
  ranked_.erase(ranked_.begin());
  ranked_.insert(entry);
  members_.insert(trial_index);
  return true;
}

std::string JournalPath(const std::string& store_path) { return store_path + ".journal"; }

StoreWriteStats WriteStoreFromJournal(const std::string& journal_path, const CampaignConfig& config,
                                      const std::string& out_path, bool complete) {
  const auto start = std::chrono::steady_clock::now();
  const RetentionPolicy& retention = config.retention;

  // Pass 1, only for "worst n": which trials the policy keeps in the end.
  std::optional<WorstSet> worst;
  if (retention.mode == RetentionPolicy::Mode::kWorst) {
    worst.emplace(static_cast<std::size_t>(retention.worst), LargerIsWorse(retention.metric));
    JournalReader reader(journal_path);
    while (auto r = reader.Next()) worst->Offer(r->Value(retention.metric), r->trial_index);
  }

  JournalReader reader(journal_path);
  const JournalHeader& header = reader.header();
  const fs::path target(out_path);
  fs::path dir = target.parent_path();
  if (dir.empty()) dir = ".";
  const std::string temporary =
      (dir / fmt::format(".{}.tmp-{}", target.filename().string(), ::getpid())).string();
  // A write that fails part way (a full disk) leaves no temporary file.
  struct RemoveUnlessMoved {
    const std::string& path;
    bool moved = false;
    ~RemoveUnlessMoved() {
      std::error_code ignored;
      if (!moved) fs::remove(path, ignored);
    }
  } cleanup{temporary};

  StoreWriteStats stats;
  {
    h5::File file = h5::File::Create(temporary, h5::CreateMode::kTruncate, h5::Format::kV18);
    file.SetAttribute("corridor_version", kVersion);
    file.SetAttribute("created_utc", header.created_utc);
    file.SetAttribute("seed", static_cast<std::int64_t>(header.seed));
    file.SetAttribute("trials_planned", header.trials_planned);
    file.SetAttribute("config_yaml", header.config_yaml);
    file.SetAttribute("mission_yaml", header.mission_yaml);
    file.SetAttribute("guidance", config.guidance_mode);
    file.SetAttribute("retention", retention.Describe());
    const mission::Mission& m = config.mission;
    file.SetAttribute("limit_heat_rate_W_m2", m.limits.heat_rate_W_m2);
    file.SetAttribute("limit_dynamic_pressure_Pa", m.limits.dynamic_pressure_Pa);
    file.SetAttribute("limit_normal_load_g", m.limits.normal_load_g);
    file.SetAttribute("target_altitude_m", m.target.altitude_m);
    file.SetAttribute("target_longitude_deg", m.target.longitude_deg);
    file.SetAttribute("target_latitude_deg", m.target.latitude_deg);
    file.SetAttribute("target_flight_path_deg", m.target.flight_path_deg);
    file.SetAttribute("target_heading_deg", m.target.heading_deg);

    h5::Group trials = file.CreateGroup("/trials");
    Column<std::int64_t> trial_index(trials, "trial_index", nullptr);
    Column<std::int32_t> status(trials, "status", nullptr);
    Column<std::string> failure_reason(trials, "failure_reason", nullptr);
    std::vector<Column<double>> values;
    for (const DoubleColumn& c : TrialDoubleColumns()) values.emplace_back(trials, c.name, c.units);
    Column<std::int32_t> solver_calls(trials, "solver_calls", nullptr);
    Column<std::int32_t> solver_failures(trials, "solver_failures", nullptr);
    h5::Group inputs_group = file.CreateGroup("/trials/inputs");
    const std::vector<std::string> input_names = config.dispersions.InputNames();
    std::vector<Column<double>> inputs;
    for (const std::string& name : input_names) {
      const std::string units = InputUnits(name);
      inputs.emplace_back(inputs_group, name, units.c_str());
    }

    h5::Group cycles = file.CreateGroup("/cycles");
    Column<std::int64_t> c_trial(cycles, "trial_index", nullptr);
    Column<std::int32_t> c_cycle(cycles, "cycle", nullptr);
    Column<double> c_time(cycles, "time_s", "s");
    Column<double> c_ref_s(cycles, "reference_solve_s", "s");
    Column<double> c_trk_s(cycles, "tracking_solve_s", "s");
    Column<std::int32_t> c_ref_it(cycles, "reference_iterations", nullptr);
    Column<std::int32_t> c_trk_it(cycles, "tracking_iterations", nullptr);
    Column<std::string> c_ref_st(cycles, "reference_status", nullptr);
    Column<std::string> c_trk_st(cycles, "tracking_status", nullptr);
    Column<std::uint8_t> c_fallback(cycles, "fallback", nullptr);
    file.CreateGroup("/trajectories");

    std::int64_t expected = 0;
    while (auto r = reader.Next()) {
      if (r->trial_index != expected) {
        throw std::runtime_error(
            fmt::format("the journal '{}' holds trial {} where trial {} was expected", journal_path,
                        r->trial_index, expected));
      }
      if (r->inputs.size() != input_names.size()) {
        throw std::runtime_error(
            fmt::format("the journal '{}' holds {} inputs for trial {}, "
                        "the campaign has {}",
                        journal_path, r->inputs.size(), r->trial_index, input_names.size()));
      }
      ++expected;
      ++stats.trials;
      if (r->status != 0) ++stats.failed;
      trial_index.Push(r->trial_index);
      status.Push(r->status);
      failure_reason.Push(r->failure_reason);
      for (std::size_t i = 0; i < values.size(); ++i) values[i].Push(r->values[i]);
      solver_calls.Push(r->solver_calls);
      solver_failures.Push(r->solver_failures);
      for (std::size_t i = 0; i < inputs.size(); ++i) inputs[i].Push(r->inputs[i]);
      for (const guidance::CycleRecord& c : r->cycles) {
        c_trial.Push(r->trial_index);
        c_cycle.Push(c.cycle);
        c_time.Push(c.time_s);
        c_ref_s.Push(c.reference_solve_s);
        c_trk_s.Push(c.tracking_solve_s);
        c_ref_it.Push(c.reference_iterations);
        c_trk_it.Push(c.tracking_iterations);
        c_ref_st.Push(c.reference_status);
        c_trk_st.Push(c.tracking_status);
        c_fallback.Push(c.fallback ? std::uint8_t{1} : std::uint8_t{0});
      }
      const bool keep = r->trajectory && (!worst || worst->Contains(r->trial_index));
      if (keep) {
        h5::Group g = file.CreateGroup(TrajectoryGroupName(r->trial_index));
        for (const plant::Trajectory::Column& col : r->trajectory->Columns()) {
          h5::Dataset d = g.WriteDataset<double>(col.name, *col.values);
          d.SetUnits(col.units);
        }
        ++stats.trajectories;
      }
    }
    trial_index.Flush();
    status.Flush();
    failure_reason.Flush();
    for (Column<double>& c : values) c.Flush();
    solver_calls.Flush();
    solver_failures.Flush();
    for (Column<double>& c : inputs) c.Flush();
    c_trial.Flush();
    c_cycle.Flush();
    c_time.Flush();
    c_ref_s.Flush();
    c_trk_s.Flush();
    c_ref_it.Flush();
    c_trk_it.Flush();
    c_ref_st.Flush();
    c_trk_st.Flush();
    c_fallback.Flush();
    const bool all_stored = complete && stats.trials == header.trials_planned;
    file.SetAttribute("complete", static_cast<std::uint8_t>(all_stored ? 1 : 0));
    file.SetAttribute("trials_stored", stats.trials);
    file.Sync();
    file.Close();
  }
  std::error_code ec;
  fs::rename(temporary, out_path, ec);
  if (ec) {
    throw std::runtime_error(
        fmt::format("cannot move the store into place as '{}': {}", out_path, ec.message()));
  }
  cleanup.moved = true;
  SyncPath(dir.string(), true);
  stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return stats;
}

StoreInfo ReadStoreInfo(const std::string& path) {
  const h5::File file = h5::File::Open(path, h5::OpenMode::kReadOnly);
  for (const char* name : {"config_yaml", "mission_yaml", "seed", "trials_planned"}) {
    if (!file.HasAttribute(name)) {
      throw InputError(path, 0, name, "a Corridor campaign store (the root attribute is missing)");
    }
  }
  StoreInfo info;
  info.config_yaml = file.GetAttribute<std::string>("config_yaml");
  info.mission_yaml = file.GetAttribute<std::string>("mission_yaml");
  info.guidance = file.HasAttribute("guidance") ? file.GetAttribute<std::string>("guidance") : "";
  info.created_utc =
      file.HasAttribute("created_utc") ? file.GetAttribute<std::string>("created_utc") : "";
  info.seed = static_cast<std::uint64_t>(file.GetAttribute<std::int64_t>("seed"));
  info.trials_planned = file.GetAttribute<std::int64_t>("trials_planned");
  info.complete = file.HasAttribute("complete") && file.GetAttribute<std::uint8_t>("complete") != 0;
  info.trials_stored =
      file.IsDataset("/trials/trial_index")
          ? static_cast<std::int64_t>(file.OpenDataset("/trials/trial_index").Rows())
          : 0;
  return info;
}

std::optional<TrialRecord> ReadStoredTrial(const std::string& path, std::int64_t trial_index) {
  const h5::File file = h5::File::Open(path, h5::OpenMode::kReadOnly);
  const std::vector<std::int64_t> index = file.ReadDataset<std::int64_t>("/trials/trial_index");
  std::size_t row = index.size();
  for (std::size_t i = 0; i < index.size(); ++i) {
    if (index[i] == trial_index) {
      row = i;
      break;
    }
  }
  if (row == index.size()) return std::nullopt;
  TrialRecord r;
  r.trial_index = trial_index;
  r.status = file.OpenDataset("/trials/status").ReadRows<std::int32_t>(row, 1).at(0);
  r.failure_reason = file.OpenDataset("/trials/failure_reason").ReadRows<std::string>(row, 1).at(0);
  for (const DoubleColumn& c : TrialDoubleColumns()) {
    const std::string dataset = std::string("/trials/") + c.name;
    if (!file.IsDataset(dataset)) {
      throw InputError(path, 0, dataset,
                       "expected this column of the store schema (stores written by Corridor "
                       "before the lift-up bounds lack the lift_up_* columns; run such a "
                       "campaign again with this version to rerun its trials)");
    }
    r.values.push_back(file.OpenDataset(dataset).ReadRows<double>(row, 1).at(0));
  }
  r.solver_calls = file.OpenDataset("/trials/solver_calls").ReadRows<std::int32_t>(row, 1).at(0);
  r.solver_failures =
      file.OpenDataset("/trials/solver_failures").ReadRows<std::int32_t>(row, 1).at(0);
  const h5::Group inputs = file.OpenGroup("/trials/inputs");
  for (const std::string& name : inputs.DatasetNames()) {
    r.inputs.push_back(inputs.OpenDataset(name).ReadRows<double>(row, 1).at(0));
  }
  if (file.IsDataset("/cycles/trial_index")) {
    const std::vector<std::int64_t> owner = file.ReadDataset<std::int64_t>("/cycles/trial_index");
    const auto cycle = file.ReadDataset<std::int32_t>("/cycles/cycle");
    const auto time_s = file.ReadDataset<double>("/cycles/time_s");
    const auto ref_s = file.ReadDataset<double>("/cycles/reference_solve_s");
    const auto trk_s = file.ReadDataset<double>("/cycles/tracking_solve_s");
    const auto ref_it = file.ReadDataset<std::int32_t>("/cycles/reference_iterations");
    const auto trk_it = file.ReadDataset<std::int32_t>("/cycles/tracking_iterations");
    const auto ref_st = file.ReadDataset<std::string>("/cycles/reference_status");
    const auto trk_st = file.ReadDataset<std::string>("/cycles/tracking_status");
    const auto fallback = file.ReadDataset<std::uint8_t>("/cycles/fallback");
    for (std::size_t i = 0; i < owner.size(); ++i) {
      if (owner[i] != trial_index) continue;
      guidance::CycleRecord c;
      c.cycle = cycle.at(i);
      c.time_s = time_s.at(i);
      c.reference_solve_s = ref_s.at(i);
      c.tracking_solve_s = trk_s.at(i);
      c.reference_iterations = ref_it.at(i);
      c.tracking_iterations = trk_it.at(i);
      c.reference_status = ref_st.at(i);
      c.tracking_status = trk_st.at(i);
      c.fallback = fallback.at(i) != 0;
      r.cycles.push_back(std::move(c));
    }
  }
  const std::string group = TrajectoryGroupName(trial_index);
  if (file.IsGroup(group)) {
    plant::Trajectory t;
    const h5::Group g = file.OpenGroup(group);
    auto read = [&g](const char* name) { return g.ReadDataset<double>(name); };
    t.time_s = read("time_s");
    t.altitude_m = read("altitude_m");
    t.longitude_deg = read("longitude_deg");
    t.latitude_deg = read("latitude_deg");
    t.speed_m_s = read("speed_m_s");
    t.flight_path_deg = read("flight_path_deg");
    t.heading_deg = read("heading_deg");
    t.bank_deg = read("bank_deg");
    t.bank_rate_deg_s = read("bank_rate_deg_s");
    t.heat_rate_W_m2 = read("heat_rate_W_m2");
    t.dynamic_pressure_Pa = read("dynamic_pressure_Pa");
    t.normal_load_g = read("normal_load_g");
    r.trajectory = std::move(t);
  }
  return r;
}

}  // namespace corridor::montecarlo
