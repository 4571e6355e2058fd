#include "reports/store_reader.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/common/error.h"
#include "core/h5/h5.h"
#include "core/io/mission_files.h"

namespace corridor::reports {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Throws the InputError of a store that lacks or misrepresents something.
[[noreturn]] void Bad(const std::string& path, const std::string& field,
                      const std::string& expected) {
  throw InputError(path, 0, field, "expected " + expected);
}

std::string ReadStringAttribute(const h5::Object& object, const std::string& name,
                                const std::string& file, bool required) {
  const std::string field = object.path() == "/" ? "/@" + name : object.path() + "@" + name;
  if (!object.HasAttribute(name)) {
    if (required) Bad(file, field, "a string attribute (the campaign store schema requires it)");
    return {};
  }
  try {
    return object.GetAttribute<std::string>(name);
  } catch (const h5::Error&) {
    Bad(file, field, "a string attribute");
  }
}

std::int64_t ReadIntAttribute(const h5::Object& object, const std::string& name,
                              const std::string& file) {
  const std::string field = "/@" + name;
  if (!object.HasAttribute(name)) {
    Bad(file, field, "an integer attribute (the campaign store schema requires it)");
  }
  try {
    return object.GetAttribute<std::int64_t>(name);
  } catch (const h5::Error&) {
    Bad(file, field, "an integer attribute");
  }
}

double ReadOptionalDouble(const h5::Object& object, const std::string& name,
                          const std::string& file) {
  if (!object.HasAttribute(name)) return kNaN;
  try {
    return object.GetAttribute<double>(name);
  } catch (const h5::Error&) {
    Bad(file, "/@" + name, "a floating-point attribute");
  }
}

// The units attribute of a dataset, empty when it has none or it is not a
// string.
std::string UnitsOf(const h5::Dataset& dataset) {
  if (!dataset.HasAttribute("units")) return {};
  try {
    return dataset.Units();
  } catch (const h5::Error&) {
    return {};
  }
}

bool IsNumeric(const h5::Dataset& dataset) {
  try {
    const h5::ElementType type = dataset.Type();
    return type != h5::ElementType::kString;
  } catch (const h5::Error&) {
    return false;
  }
}

// Reads every 1-D numeric dataset directly inside group (sorted by name). A
// dataset whose rank is not 1 or whose type is not numeric is skipped unless
// it is named in required_numeric, which makes it an InputError.
std::vector<NumericColumn> ReadNumericColumns(const h5::Group& group, const std::string& file,
                                              const std::vector<std::string>& required_numeric) {
  std::vector<NumericColumn> columns;
  for (const std::string& name : group.DatasetNames()) {
    const h5::Dataset dataset = group.OpenDataset(name);
    const bool required =
        std::find(required_numeric.begin(), required_numeric.end(), name) != required_numeric.end();
    const std::string field = dataset.path();
    if (dataset.Rank() != 1 || !IsNumeric(dataset)) {
      if (required) Bad(file, field, "a 1-D numeric dataset");
      continue;
    }
    NumericColumn column;
    column.name = name;
    column.units = UnitsOf(dataset);
    try {
      column.values = dataset.ReadAsDouble();
    } catch (const h5::Error& e) {
      Bad(file, field, fmt::format("a readable 1-D numeric dataset ({})", e.detail()));
    }
    columns.push_back(std::move(column));
  }
  return columns;
}

std::vector<std::int64_t> AsIntegers(const std::vector<double>& values, const std::string& file,
                                     const std::string& field) {
  std::vector<std::int64_t> out;
  out.reserve(values.size());
  for (const double v : values) {
    if (!std::isfinite(v) || v != std::floor(v)) Bad(file, field, "integer values");
    out.push_back(static_cast<std::int64_t>(v));
  }
  return out;
}

std::vector<double> ReadSeries(const h5::Group& group, const char* name) {
  if (!group.IsDataset(name)) return {};
  const h5::Dataset dataset = group.OpenDataset(name);
  if (dataset.Rank() != 1 || !IsNumeric(dataset)) return {};
  return dataset.ReadAsDouble();
}

// A trajectory group's series, checked for equal lengths.
TrajectorySeries ReadTrajectoryGroup(const h5::Group& g, const std::string& path) {
  TrajectorySeries t;
  try {
    t.time_s = ReadSeries(g, "time_s");
    t.altitude_m = ReadSeries(g, "altitude_m");
    t.speed_m_s = ReadSeries(g, "speed_m_s");
    t.heat_rate_W_m2 = ReadSeries(g, "heat_rate_W_m2");
    t.dynamic_pressure_Pa = ReadSeries(g, "dynamic_pressure_Pa");
    t.normal_load_g = ReadSeries(g, "normal_load_g");
    t.longitude_deg = ReadSeries(g, "longitude_deg");
    t.latitude_deg = ReadSeries(g, "latitude_deg");
  } catch (const h5::Error& e) {
    Bad(path, g.path(), fmt::format("a readable trajectory group ({})", e.detail()));
  }
  const std::size_t n = t.time_s.size();
  for (std::vector<double>* s :
       {&t.altitude_m, &t.speed_m_s, &t.heat_rate_W_m2, &t.dynamic_pressure_Pa, &t.normal_load_g,
        &t.longitude_deg, &t.latitude_deg}) {
    if (!s->empty() && s->size() != n) {
      Bad(path, g.path(), "trajectory datasets of equal length");
    }
  }
  return t;
}

void ReadTrajectories(const h5::File& file, const std::string& path, const ReadOptions& options,
                      Store& store) {
  if (!file.IsGroup("/trajectories")) return;
  const h5::Group group = file.OpenGroup("/trajectories");
  std::vector<std::pair<std::int64_t, std::string>> named;
  for (const std::string& name : group.GroupNames()) {
    if (name.empty() ||
        !std::all_of(name.begin(), name.end(), [](char c) { return c >= '0' && c <= '9'; })) {
      continue;
    }
    named.emplace_back(std::stoll(name), name);
  }
  std::sort(named.begin(), named.end());
  for (const auto& entry : named) store.trajectory_trials.push_back(entry.first);
  if (options.trajectories && file.IsGroup("/nominal")) {
    const h5::Group nominal = file.OpenGroup("/nominal");
    store.nominal = ReadTrajectoryGroup(nominal, path);
    store.nominal->trial_index = -1;
    if (nominal.HasAttribute("source")) {
      store.nominal_source = ReadStringAttribute(nominal, "source", path, false);
    }
  }
  if (!options.trajectories || named.empty() || options.max_trajectories == 0) return;
  // Pick at most max_trajectories groups spread evenly over the stored ones.
  std::vector<std::size_t> picks;
  if (named.size() <= options.max_trajectories) {
    for (std::size_t i = 0; i < named.size(); ++i) picks.push_back(i);
  } else {
    for (std::size_t j = 0; j < options.max_trajectories; ++j) {
      picks.push_back(j * named.size() / options.max_trajectories);
    }
  }
  for (const std::size_t i : picks) {
    TrajectorySeries t = ReadTrajectoryGroup(group.OpenGroup(named[i].second), path);
    t.trial_index = named[i].first;
    if (!t.time_s.empty()) store.trajectories.push_back(std::move(t));
  }
}

CycleTable ReadCycles(const h5::Group& group, const std::string& path) {
  CycleTable table;
  table.numeric = ReadNumericColumns(group, path, {});
  bool have_rows = false;
  auto check_rows = [&](std::size_t n, const std::string& field) {
    if (!have_rows) {
      table.rows = n;
      have_rows = true;
    } else if (n != table.rows) {
      Bad(path, field, fmt::format("{} rows, as every /cycles column has", table.rows));
    }
  };
  for (const NumericColumn& c : table.numeric) check_rows(c.values.size(), "/cycles/" + c.name);
  for (const std::string& name : group.DatasetNames()) {
    const h5::Dataset dataset = group.OpenDataset(name);
    if (dataset.Rank() != 1) continue;
    bool is_string = false;
    try {
      is_string = dataset.Type() == h5::ElementType::kString;
    } catch (const h5::Error&) {
      continue;
    }
    if (!is_string) continue;
    std::vector<std::string> values = dataset.Read<std::string>();
    check_rows(values.size(), dataset.path());
    table.text.emplace_back(name, std::move(values));
  }
  return table;
}

}  // namespace

const NumericColumn* CycleTable::Find(const std::string& name) const {
  for (const NumericColumn& c : numeric) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

std::size_t Store::Failed() const {
  return static_cast<std::size_t>(
      std::count_if(status.begin(), status.end(), [](std::int64_t s) { return s != 0; }));
}

const NumericColumn* Store::Find(const std::string& name) const {
  const std::string prefix = "inputs/";
  if (name.rfind(prefix, 0) == 0) {
    const std::string input = name.substr(prefix.size());
    for (const NumericColumn& c : inputs) {
      if (c.name == input) return &c;
    }
    return nullptr;
  }
  for (const NumericColumn& c : columns) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

double Store::Limit(const std::string& constraint) const {
  if (constraint == "heat_rate") return limit_heat_rate_W_m2;
  if (constraint == "dynamic_pressure") return limit_dynamic_pressure_Pa;
  if (constraint == "normal_load") return limit_normal_load_g;
  return kNaN;
}

namespace {

// Rows are trials 0 <= k < trials_planned in increasing order, each once, and
// the trials_stored attribute (when present) counts them.
void ValidateTrialIndex(const h5::File& file, const std::string& path, const Store& store) {
  if (store.trials_planned < 0) Bad(path, "/@trials_planned", "a non-negative trial count");
  for (std::size_t i = 0; i < store.trial_index.size(); ++i) {
    const std::int64_t k = store.trial_index[i];
    if (k < 0 || k >= store.trials_planned) {
      Bad(path, "/trials/trial_index",
          fmt::format("trial indices in [0, {}) (trials_planned); row {} holds {}",
                      store.trials_planned, i, k));
    }
    if (i > 0 && k <= store.trial_index[i - 1]) {
      Bad(path, "/trials/trial_index",
          fmt::format("distinct trial indices in increasing order; row {} holds {} after {}", i, k,
                      store.trial_index[i - 1]));
    }
  }
  if (file.HasAttribute("trials_stored")) {
    std::int64_t stored = 0;
    try {
      stored = file.GetAttribute<std::int64_t>("trials_stored");
    } catch (const h5::Error&) {
      Bad(path, "/@trials_stored", "an integer attribute (the number of /trials rows)");
    }
    if (stored != static_cast<std::int64_t>(store.trial_index.size())) {
      Bad(path, "/@trials_stored",
          fmt::format("the number of /trials rows ({}), found {}", store.trial_index.size(),
                      stored));
    }
  }
}

// The Saltelli design attributes and columns, all or none.
void ReadDesign(const h5::File& file, const h5::Group& trials, const std::string& path,
                std::size_t rows, Store& store) {
  store.sampling_design = ReadStringAttribute(file, "sampling_design", path, false);
  if (store.sampling_design.empty()) return;
  if (store.sampling_design != "saltelli") {
    Bad(path, "/@sampling_design", fmt::format("'saltelli', found '{}'", store.sampling_design));
  }
  store.design_base_samples = ReadIntAttribute(file, "design_base_samples", path);
  if (store.design_base_samples < 1) {
    Bad(path, "/@design_base_samples", "a positive number of design rows");
  }
  const std::string inputs = ReadStringAttribute(file, "design_inputs", path, true);
  std::size_t start = 0;
  while (start <= inputs.size()) {
    const std::size_t comma = std::min(inputs.find(',', start), inputs.size());
    store.design_inputs.push_back(inputs.substr(start, comma - start));
    start = comma + 1;
  }
  for (const std::string& name : store.design_inputs) {
    const bool stored = std::any_of(store.inputs.begin(), store.inputs.end(),
                                    [&](const NumericColumn& c) { return c.name == name; });
    if (!stored) {
      Bad(path, "/@design_inputs",
          fmt::format("names of /trials/inputs columns, separated by commas; '{}' is none", name));
    }
  }
  if (!trials.IsGroup("design")) {
    Bad(path, "/trials/design", "the group of design coordinates (matrix, row)");
  }
  const h5::Group design = trials.OpenGroup("design");
  for (const char* name : {"matrix", "row"}) {
    if (!design.IsDataset(name)) {
      Bad(path, std::string("/trials/design/") + name, "a 1-D integer dataset");
    }
  }
  const std::vector<NumericColumn> columns = ReadNumericColumns(design, path, {"matrix", "row"});
  const auto max_matrix = static_cast<std::int64_t>(store.design_inputs.size()) + 2;
  for (const NumericColumn& c : columns) {
    if (c.values.size() != rows) {
      Bad(path, "/trials/design/" + c.name,
          fmt::format("{} rows, as /trials/trial_index has", rows));
    }
    std::vector<std::int64_t> values = AsIntegers(c.values, path, "/trials/design/" + c.name);
    for (const std::int64_t v : values) {
      if (v < 0 || (c.name == "matrix" && v >= max_matrix)) {
        Bad(path, "/trials/design/" + c.name,
            c.name == "matrix" ? fmt::format("matrix codes in [0, {})", max_matrix)
                               : std::string("non-negative row numbers"));
      }
    }
    (c.name == "matrix" ? store.design_matrix : store.design_row) = std::move(values);
  }
}

Store ReadStoreUnguarded(const std::string& path, const ReadOptions& options) {
  // File::Open throws InputError for a missing or non-HDF5 path. A store that
  // a campaign is still writing (or whose writer died) in SWMR mode is read
  // with the SWMR read flag.
  const h5::File file = [&]() {
    try {
      return h5::File::Open(path, h5::OpenMode::kReadOnly);
    } catch (const h5::Error&) {
      try {
        return h5::File::Open(path, h5::OpenMode::kSwmrRead);
      } catch (const h5::Error& e) {
        throw InputError(path, 0, "",
                         fmt::format("expected a readable HDF5 campaign store ({})", e.what()));
      }
    }
  }();
  Store store;
  store.path = path;
  try {
    store.corridor_version = ReadStringAttribute(file, "corridor_version", path, true);
    store.created_utc = ReadStringAttribute(file, "created_utc", path, true);
    store.seed = ReadIntAttribute(file, "seed", path);
    store.trials_planned = ReadIntAttribute(file, "trials_planned", path);
    store.config_yaml = ReadStringAttribute(file, "config_yaml", path, true);
    store.mission_yaml = ReadStringAttribute(file, "mission_yaml", path, false);
    store.mission_files = io::ReadMissionFiles(file);
    store.guidance = ReadStringAttribute(file, "guidance", path, false);
    if (file.HasAttribute("complete")) {
      try {
        store.complete = file.GetAttribute<std::int64_t>("complete") != 0;
      } catch (const h5::Error&) {
        Bad(path, "/@complete", "an integer attribute (1 once every planned trial is stored)");
      }
    }
    store.stop_decision = ReadStringAttribute(file, "stop_decision", path, false);
    store.limit_heat_rate_W_m2 = ReadOptionalDouble(file, "limit_heat_rate_W_m2", path);
    store.limit_dynamic_pressure_Pa = ReadOptionalDouble(file, "limit_dynamic_pressure_Pa", path);
    store.limit_normal_load_g = ReadOptionalDouble(file, "limit_normal_load_g", path);
    store.target_altitude_m = ReadOptionalDouble(file, "target_altitude_m", path);
    store.target_longitude_deg = ReadOptionalDouble(file, "target_longitude_deg", path);
    store.target_latitude_deg = ReadOptionalDouble(file, "target_latitude_deg", path);
    store.target_heading_deg = ReadOptionalDouble(file, "target_heading_deg", path);

    if (!file.IsGroup("/trials")) Bad(path, "/trials", "the group of per-trial columns");
    const h5::Group trials = file.OpenGroup("/trials");
    for (const char* required : kRequiredTrialColumns) {
      if (!trials.IsDataset(required)) {
        Bad(path, std::string("/trials/") + required,
            "a 1-D dataset (the campaign store schema requires it)");
      }
    }
    std::vector<std::string> required_numeric;
    for (const char* required : kRequiredTrialColumns) {
      if (std::string(required) != "failure_reason") required_numeric.emplace_back(required);
    }
    store.columns = ReadNumericColumns(trials, path, required_numeric);
    const std::size_t rows = store.Find("trial_index")->values.size();
    for (const NumericColumn& c : store.columns) {
      if (c.values.size() != rows) {
        Bad(path, "/trials/" + c.name, fmt::format("{} rows, as /trials/trial_index has", rows));
      }
    }
    store.trial_index = AsIntegers(store.Find("trial_index")->values, path, "/trials/trial_index");
    ValidateTrialIndex(file, path, store);
    store.status = AsIntegers(store.Find("status")->values, path, "/trials/status");
    {
      const h5::Dataset reasons = trials.OpenDataset("failure_reason");
      if (reasons.Rank() != 1) Bad(path, "/trials/failure_reason", "a 1-D string dataset");
      try {
        store.failure_reason = reasons.Read<std::string>();
      } catch (const h5::Error&) {
        Bad(path, "/trials/failure_reason", "a 1-D string dataset");
      }
      if (store.failure_reason.size() != rows) {
        Bad(path, "/trials/failure_reason",
            fmt::format("{} rows, as /trials/trial_index has", rows));
      }
    }
    if (trials.IsGroup("inputs")) {
      store.inputs = ReadNumericColumns(trials.OpenGroup("inputs"), path, {});
      for (const NumericColumn& c : store.inputs) {
        if (c.values.size() != rows) {
          Bad(path, "/trials/inputs/" + c.name,
              fmt::format("{} rows, as /trials/trial_index has", rows));
        }
      }
    }
    ReadDesign(file, trials, path, rows, store);
    if (file.IsGroup("/cycles")) store.cycles = ReadCycles(file.OpenGroup("/cycles"), path);
    ReadTrajectories(file, path, options, store);
  } catch (const h5::Error& e) {
    // Anything else HDF5 refuses to read makes the store unreadable input.
    throw InputError(path, 0, e.object_path().empty() ? "/" : e.object_path(),
                     fmt::format("expected a readable campaign store ({})", e.what()));
  }
  return store;
}

}  // namespace

Store ReadStore(const std::string& path, const ReadOptions& options) {
  // A damaged store must not crash the command through libhdf5: the same
  // read runs in a child process first (core/h5/h5.h).
  const std::string reader = fmt::format("reports::ReadStore(trajectories={}, max={})",
                                         options.trajectories, options.max_trajectories);
  h5::ReadInChildFirst(path, reader, [&]() { (void)ReadStoreUnguarded(path, options); });
  return ReadStoreUnguarded(path, options);
}

}  // namespace corridor::reports
