#include "montecarlo/store.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <system_error>
#include <type_traits>
#include <variant>

#include "core/common/error.h"
#include "core/h5/h5.h"
#include "core/io/mission_files.h"
#include "core/io/trajectory_io.h"
#include "corridor/version.h"
#include "montecarlo/journal.h"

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

// The element type a store column holds for a field of type T.
template <class T>
using StoredType = std::conditional_t<std::is_same_v<T, bool>, std::uint8_t, T>;

// One column per field of a record table, in a group; a row per record.
template <class R>
class FieldColumns {
 public:
  FieldColumns(h5::Location& where, const std::vector<RecordField<R>>& fields) : fields_(fields) {
    for (const RecordField<R>& f : fields_) {
      std::visit(
          [&](auto member) {
            using T = std::remove_reference_t<decltype(std::declval<R&>().*member)>;
            columns_.emplace_back(std::in_place_type<Column<StoredType<T>>>, where, f.name,
                                  f.units);
          },
          f.member);
    }
  }
  void Push(const R& record) {
    for (std::size_t i = 0; i < fields_.size(); ++i) {
      VisitField(fields_[i], record, [&](const auto& v) {
        using T = std::remove_cvref_t<decltype(v)>;
        std::get<Column<StoredType<T>>>(columns_[i]).Push(static_cast<StoredType<T>>(v));
      });
    }
  }
  void Flush() {
    for (auto& c : columns_) std::visit([](auto& column) { column.Flush(); }, c);
  }

 private:
  const std::vector<RecordField<R>>& fields_;
  std::vector<std::variant<Column<std::int64_t>, Column<std::int32_t>, Column<double>,
                           Column<std::string>, Column<std::uint8_t>>>
      columns_;
};

// Sets a field from a value read from its store column.
template <class T, class S>
void Assign(T& field, const S& stored) {
  if constexpr (std::is_same_v<T, bool>) {
    field = stored != 0;
  } else {
    field = stored;
  }
}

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
                                      const std::string& out_path, bool complete,
                                      const NominalTrajectory* nominal) {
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
    h5::File file = h5::File::Create(temporary, h5::CreateMode::kTruncate);
    file.SetAttribute("corridor_version", kVersion);
    file.SetAttribute("created_utc", header.created_utc);
    file.SetAttribute("seed", static_cast<std::int64_t>(header.seed));
    file.SetAttribute("trials_planned", header.trials_planned);
    file.SetAttribute("config_yaml", header.config_yaml);
    file.SetAttribute("mission_yaml", header.mission_yaml);
    io::WriteMissionFiles(file, header.mission_files);
    file.SetAttribute("guidance", config.guidance_mode);
    file.SetAttribute("campaign_dir", config.base_dir);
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
    FieldColumns<TrialRecord> fields(trials, TrialFields());
    std::vector<Column<double>> values;
    for (const DoubleColumn& c : TrialDoubleColumns()) values.emplace_back(trials, c.name, c.units);
    h5::Group inputs_group = file.CreateGroup("/trials/inputs");
    const std::vector<std::string> input_names = config.dispersions.InputNames();
    std::vector<Column<double>> inputs;
    for (const std::string& name : input_names) {
      const std::string units = InputUnits(name);
      inputs.emplace_back(inputs_group, name, units.c_str());
    }

    // A Saltelli design: its layout, and each trial's coordinates in it.
    const std::optional<dispersions::SaltelliDesign>& design = config.dispersions.saltelli_design();
    std::optional<Column<std::int64_t>> design_matrix;
    std::optional<Column<std::int64_t>> design_row;
    if (design) {
      file.SetAttribute("sampling_design", std::string(dispersions::SaltelliDesign::Name()));
      file.SetAttribute("design_base_samples", static_cast<std::int64_t>(design->base_samples()));
      file.SetAttribute("design_inputs",
                        fmt::format("{}", fmt::join(config.dispersions.SamplerDimensions(), ",")));
      h5::Group design_group = file.CreateGroup("/trials/design");
      design_matrix.emplace(design_group, "matrix", nullptr);
      design_row.emplace(design_group, "row", nullptr);
    }

    h5::Group cycles = file.CreateGroup("/cycles");
    Column<std::int64_t> cycle_owner(cycles, "trial_index", nullptr);
    FieldColumns<guidance::CycleRecord> cycle_fields(cycles, CycleFields());
    file.CreateGroup("/trajectories");
    if (nominal != nullptr && !nominal->trajectory.time_s.empty()) {
      io::WriteTrajectory(file, "/nominal", nominal->trajectory);
      file.OpenGroup("/nominal").SetAttribute("source", nominal->source);
    }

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
      fields.Push(*r);
      for (std::size_t i = 0; i < values.size(); ++i) values[i].Push(r->values[i]);
      for (std::size_t i = 0; i < inputs.size(); ++i) inputs[i].Push(r->inputs[i]);
      if (design) {
        const dispersions::DesignCoordinates at =
            design->Locate(static_cast<std::uint64_t>(r->trial_index));
        design_matrix->Push(at.matrix);
        design_row->Push(static_cast<std::int64_t>(at.row));
      }
      for (const guidance::CycleRecord& c : r->cycles) {
        cycle_owner.Push(r->trial_index);
        cycle_fields.Push(c);
      }
      const bool keep = r->trajectory && (!worst || worst->Contains(r->trial_index));
      if (keep) {
        io::WriteTrajectory(file, TrajectoryGroupName(r->trial_index), *r->trajectory);
        ++stats.trajectories;
      }
    }
    fields.Flush();
    for (Column<double>& c : values) c.Flush();
    for (Column<double>& c : inputs) c.Flush();
    if (design) {
      design_matrix->Flush();
      design_row->Flush();
    }
    cycle_owner.Flush();
    cycle_fields.Flush();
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

namespace {

StoreInfo ReadStoreInfoUnguarded(const std::string& path) {
  const h5::File file = h5::File::Open(path, h5::OpenMode::kReadOnly);
  for (const char* name : {"config_yaml", "mission_yaml", "seed", "trials_planned"}) {
    if (!file.HasAttribute(name)) {
      throw InputError(path, 0, name, "a Corridor campaign store (the root attribute is missing)");
    }
  }
  StoreInfo info;
  info.config_yaml = file.GetAttribute<std::string>("config_yaml");
  info.mission_yaml = file.GetAttribute<std::string>("mission_yaml");
  info.mission_files = io::ReadMissionFiles(file);
  info.guidance = file.HasAttribute("guidance") ? file.GetAttribute<std::string>("guidance") : "";
  info.campaign_dir =
      file.HasAttribute("campaign_dir") ? file.GetAttribute<std::string>("campaign_dir") : "";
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

std::optional<TrialRecord> ReadStoredTrialUnguarded(const std::string& path,
                                                    std::int64_t trial_index) {
  const h5::File file = h5::File::Open(path, h5::OpenMode::kReadOnly);
  const std::vector<std::int64_t> index = file.ReadDataset<std::int64_t>("/trials/trial_index");
  // A store that contradicts itself cannot say which row is the trial: the
  // writer stores each trial once, with a non-negative index.
  std::set<std::int64_t> seen;
  std::size_t row = index.size();
  for (std::size_t i = 0; i < index.size(); ++i) {
    if (index[i] < 0 || !seen.insert(index[i]).second) {
      throw InputError(path, 0, "/trials/trial_index",
                       fmt::format("unique non-negative trial indices (row {} holds {}{})", i,
                                   index[i], index[i] < 0 ? "" : ", stored before"));
    }
    if (index[i] == trial_index) row = i;
  }
  if (row == index.size()) return std::nullopt;
  TrialRecord r;
  for (const RecordField<TrialRecord>& f : TrialFields()) {
    const h5::Dataset d = file.OpenDataset(std::string("/trials/") + f.name);
    VisitField(f, r, [&](auto& v) {
      using T = std::remove_reference_t<decltype(v)>;
      Assign(v, d.ReadRows<StoredType<T>>(row, 1).at(0));
    });
  }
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
  const h5::Group inputs = file.OpenGroup("/trials/inputs");
  for (const std::string& name : inputs.DatasetNames()) {
    r.inputs.push_back(inputs.OpenDataset(name).ReadRows<double>(row, 1).at(0));
  }
  if (file.IsDataset("/cycles/trial_index")) {
    const std::vector<std::int64_t> owner = file.ReadDataset<std::int64_t>("/cycles/trial_index");
    std::vector<std::size_t> rows;
    for (std::size_t i = 0; i < owner.size(); ++i) {
      if (owner[i] == trial_index) rows.push_back(i);
    }
    r.cycles.resize(rows.size());
    for (const RecordField<guidance::CycleRecord>& f : CycleFields()) {
      if (!file.IsDataset(std::string("/cycles/") + f.name)) {
        throw InputError(path, 0, std::string("/cycles/") + f.name,
                         "expected this column of the store schema (stores written by Corridor "
                         "before the in-flight aerodynamic estimate lack /cycles/lift_estimate "
                         "and /cycles/drag_estimate; run such a campaign again with this version "
                         "to rerun its trials)");
      }
      std::visit(
          [&](auto member) {
            using T =
                std::remove_reference_t<decltype(std::declval<guidance::CycleRecord&>().*member)>;
            const auto column = file.ReadDataset<StoredType<T>>(std::string("/cycles/") + f.name);
            for (std::size_t k = 0; k < rows.size(); ++k) {
              Assign(r.cycles[k].*member, column.at(rows[k]));
            }
          },
          f.member);
    }
  }
  const std::string group = TrajectoryGroupName(trial_index);
  if (file.IsGroup(group)) r.trajectory = io::ReadTrajectory(file, group);
  return r;
}

}  // namespace

// A damaged store must not crash resume or rerun through libhdf5: each read
// runs in a child process first (core/h5/h5.h).
StoreInfo ReadStoreInfo(const std::string& path) {
  h5::ReadInChildFirst(path, "montecarlo::ReadStoreInfo",
                       [&]() { (void)ReadStoreInfoUnguarded(path); });
  return ReadStoreInfoUnguarded(path);
}

std::optional<TrialRecord> ReadStoredTrial(const std::string& path, std::int64_t trial_index) {
  h5::ReadInChildFirst(path, "montecarlo::ReadStoredTrial(" + std::to_string(trial_index) + ")",
                       [&]() { (void)ReadStoredTrialUnguarded(path, trial_index); });
  return ReadStoredTrialUnguarded(path, trial_index);
}

}  // namespace corridor::montecarlo
