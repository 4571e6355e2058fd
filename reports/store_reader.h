#pragma once
// Reads a campaign store (docs/store-schema.md) into memory for reports,
// checks and comparisons.
//
// The reader knows the schema and nothing of guidance: it loads every numeric
// /trials column as doubles, the sampled inputs, the per-cycle records, the
// limits and target attributes and, on request, the retained trajectories.
//
// Error contract: a path that does not exist or is not an HDF5 file, a store
// without a required root attribute or /trials column, a column of the wrong
// type or a column whose length differs from trial_index all throw
// corridor::InputError naming the file, the offending attribute or dataset
// path, and what was expected. Nothing else of the store is required: an
// optional column or attribute that is absent simply is not there (limits and
// target values are NaN).

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace corridor::reports {

// The root attributes every store must carry (architecture.md, "Campaign
// store").
inline constexpr const char* kRequiredRootAttributes[] = {"corridor_version", "created_utc", "seed",
                                                          "trials_planned", "config_yaml"};

// The /trials columns every store must carry for a report: the identifiers
// and the three constraint margins.
inline constexpr const char* kRequiredTrialColumns[] = {
    "trial_index",       "status", "failure_reason", "margin_heat_rate", "margin_dynamic_pressure",
    "margin_normal_load"};

// The three path constraints, by the name reports use for them. The margin
// column of constraint C is "margin_" + C.
inline constexpr const char* kConstraintNames[] = {"heat_rate", "dynamic_pressure", "normal_load"};

// One numeric column, converted to double. units is the dataset's `units`
// attribute, empty when it has none.
struct NumericColumn {
  std::string name;
  std::string units;
  std::vector<double> values;
};

// A trajectory group (/trajectories/<6 digits>/). Only the series reports
// plot are loaded; a series the group lacks is left empty.
struct TrajectorySeries {
  std::int64_t trial_index = 0;
  std::vector<double> time_s;
  std::vector<double> altitude_m;
  std::vector<double> speed_m_s;
  std::vector<double> heat_rate_W_m2;
  std::vector<double> dynamic_pressure_Pa;
  std::vector<double> normal_load_g;
  std::vector<double> longitude_deg;
  std::vector<double> latitude_deg;
};

// The /cycles table: numeric columns as doubles, string columns as strings.
struct CycleTable {
  std::size_t rows = 0;
  std::vector<NumericColumn> numeric;
  std::vector<std::pair<std::string, std::vector<std::string>>> text;

  // The numeric column of that name, or nullptr.
  const NumericColumn* Find(const std::string& name) const;
};

struct Store {
  // The path the store was opened with (used verbatim in rerun commands).
  std::string path;

  // Root attributes. The optional ones are empty / NaN / absent when missing.
  std::string corridor_version;
  std::string created_utc;
  std::int64_t seed = 0;
  std::int64_t trials_planned = 0;
  std::string config_yaml;
  std::string mission_yaml;
  // Copies of the CSV tables the mission names (/mission_files; empty for a
  // mission without tables or a store written before the group existed).
  std::map<std::string, std::string> mission_files;
  std::string guidance;
  std::optional<bool> complete;
  // The sequential stopping rule's verdict (`holds`, `fails`, `undecided`)
  // when the campaign ran with --stop-when-decided; empty otherwise.
  std::string stop_decision;
  double limit_heat_rate_W_m2 = 0.0;
  double limit_dynamic_pressure_Pa = 0.0;
  double limit_normal_load_g = 0.0;
  double target_altitude_m = 0.0;
  double target_longitude_deg = 0.0;
  double target_latitude_deg = 0.0;
  // Heading at the target, clockwise from north (NaN when not recorded).
  double target_heading_deg = 0.0;

  // /trials: one entry per row, in stored order (by trial_index).
  std::vector<std::int64_t> trial_index;
  std::vector<std::int64_t> status;
  std::vector<std::string> failure_reason;
  // Every numeric /trials dataset (trial_index and status included), sorted
  // by name.
  std::vector<NumericColumn> columns;
  // Every /trials/inputs/<name> dataset, sorted by name.
  std::vector<NumericColumn> inputs;

  // A Saltelli design (campaign key sensitivity_design): the design's name
  // (root attribute sampling_design, "saltelli"; empty for a plain Monte
  // Carlo store), its planned rows N (design_base_samples), the sampled
  // inputs in design-column order (design_inputs) and, per /trials row, the
  // trial's matrix (0 A, 1 B, 2 + i A_B^(i)) and row (/trials/design/matrix
  // and /trials/design/row).
  std::string sampling_design;
  std::int64_t design_base_samples = 0;
  std::vector<std::string> design_inputs;
  std::vector<std::int64_t> design_matrix;
  std::vector<std::int64_t> design_row;

  // /cycles, when the store has it.
  std::optional<CycleTable> cycles;

  // Trial indices of the stored trajectories, ascending (always listed).
  std::vector<std::int64_t> trajectory_trials;
  // The trajectories themselves, loaded only when ReadOptions asks.
  std::vector<TrajectorySeries> trajectories;
  // /nominal: the campaign's reference (closed loop) or nominal flight (open
  // loop), loaded with the trajectories when the store has it (stores
  // written before it was added do not); its trial_index is -1.
  std::optional<TrajectorySeries> nominal;
  std::string nominal_source;  // its `source` attribute ("reference", ...)

  std::size_t trials() const { return trial_index.size(); }
  // The number of rows whose status is not 0.
  std::size_t Failed() const;
  // The /trials column (or, for "inputs/<name>", the input) of that name, or
  // nullptr when the store has none.
  const NumericColumn* Find(const std::string& name) const;
  // The limit of a constraint named as in kConstraintNames (NaN when the
  // store does not record it).
  double Limit(const std::string& constraint) const;
};

struct ReadOptions {
  // Load every retained trajectory group.
  bool trajectories = false;
  // Load at most this many trajectories (spread evenly over the stored
  // ones), to bound the time and memory of a report on a large store.
  std::size_t max_trajectories = 2000;
};

// Reads the store at path. Throws InputError as described at the top.
Store ReadStore(const std::string& path, const ReadOptions& options = {});

}  // namespace corridor::reports
