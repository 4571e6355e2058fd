#include "montecarlo/record.h"

#include <algorithm>
#include <stdexcept>
#include <type_traits>

#include "core/common/error.h"
#include "montecarlo/byte_codec.h"

namespace corridor::montecarlo {
namespace {

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

template <class T>
void PutValue(ByteEncoder& e, const T& v) {
  if constexpr (std::is_same_v<T, std::string>) {
    e.PutString(v);
  } else if constexpr (std::is_same_v<T, bool>) {
    e.Put<std::uint8_t>(v ? 1 : 0);
  } else {
    e.Put<T>(v);
  }
}

template <class T>
void GetValue(ByteDecoder& d, T& v) {
  if constexpr (std::is_same_v<T, std::string>) {
    v = d.GetString();
  } else if constexpr (std::is_same_v<T, bool>) {
    v = d.Get<std::uint8_t>() != 0;
  } else {
    v = d.Get<T>();
  }
}

template <class R>
void PutFields(ByteEncoder& e, const std::vector<RecordField<R>>& fields, const R& record) {
  for (const RecordField<R>& f : fields) {
    VisitField(f, record, [&e](const auto& v) { PutValue(e, v); });
  }
}

template <class R>
void GetFields(ByteDecoder& d, const std::vector<RecordField<R>>& fields, R& record) {
  for (const RecordField<R>& f : fields) {
    VisitField(f, record, [&d](auto& v) { GetValue(d, v); });
  }
}

}  // namespace

const std::vector<RecordField<TrialRecord>>& TrialFields() {
  static const std::vector<RecordField<TrialRecord>> fields = {
      {"trial_index", nullptr, false, &TrialRecord::trial_index},
      {"status", nullptr, false, &TrialRecord::status},
      {"failure_reason", nullptr, false, &TrialRecord::failure_reason},
      {"solver_calls", nullptr, false, &TrialRecord::solver_calls},
      {"solver_failures", nullptr, false, &TrialRecord::solver_failures},
  };
  return fields;
}

const std::vector<DoubleColumn>& TrialDoubleColumns() {
  using guidance::TrialOutcome;
  static const std::vector<DoubleColumn> columns = {
      {"final_time_s", "s", false,
       [](const TrialOutcome& o) { return o.report.flight.final_state.time_s; }},
      {"final_altitude_m", "m", false,
       [](const TrialOutcome& o) { return o.report.flight.final_state.altitude_m; }},
      {"final_longitude_deg", "deg", false,
       [](const TrialOutcome& o) { return o.report.flight.final_state.longitude_deg; }},
      {"final_latitude_deg", "deg", false,
       [](const TrialOutcome& o) { return o.report.flight.final_state.latitude_deg; }},
      {"final_speed_m_s", "m/s", false,
       [](const TrialOutcome& o) { return o.report.flight.final_state.speed_m_s; }},
      {"final_flight_path_deg", "deg", false,
       [](const TrialOutcome& o) { return o.report.flight.final_state.flight_path_deg; }},
      {"final_heading_deg", "deg", false,
       [](const TrialOutcome& o) { return o.report.flight.final_state.heading_deg; }},
      {"miss_distance_m", "m", false,
       [](const TrialOutcome& o) { return o.report.miss_distance_m; }},
      {"altitude_error_m", "m", false,
       [](const TrialOutcome& o) { return o.report.altitude_error_m; }},
      {"flight_path_error_deg", "deg", false,
       [](const TrialOutcome& o) { return o.report.flight_path_error_deg; }},
      {"heading_error_deg", "deg", false,
       [](const TrialOutcome& o) { return o.report.heading_error_deg; }},
      {"peak_heat_rate_W_m2", "W/m^2", false,
       [](const TrialOutcome& o) { return o.report.flight.heat_rate_W_m2.value; }},
      {"peak_dynamic_pressure_Pa", "Pa", false,
       [](const TrialOutcome& o) { return o.report.flight.dynamic_pressure_Pa.value; }},
      {"peak_normal_load_g", "g", false,
       [](const TrialOutcome& o) { return o.report.flight.normal_load_g.value; }},
      {"heat_load_J_m2", "J/m^2", false,
       [](const TrialOutcome& o) { return o.report.flight.heat_load_J_m2; }},
      {"margin_heat_rate", "1", false,
       [](const TrialOutcome& o) { return o.report.margin_heat_rate; }},
      {"margin_dynamic_pressure", "1", false,
       [](const TrialOutcome& o) { return o.report.margin_dynamic_pressure; }},
      {"margin_normal_load", "1", false,
       [](const TrialOutcome& o) { return o.report.margin_normal_load; }},
      {"lift_up_margin_heat_rate", "1", false,
       [](const TrialOutcome& o) { return o.lift_up.margin_heat_rate; }},
      {"lift_up_range_margin_m", "m", false,
       [](const TrialOutcome& o) { return o.lift_up.range_margin_m; }},
      // How the flight ended: the integer value of plant::Termination, whose
      // declaration in core/plant/plant.h fixes every value (0 to 7).
      {"termination_code", "1", false,
       [](const TrialOutcome& o) { return static_cast<double>(o.report.flight.termination); }},
      {"solver_time_max_s", "s", true, [](const TrialOutcome& o) { return o.solver_time_max_s; }},
      {"solver_time_total_s", "s", true,
       [](const TrialOutcome& o) { return o.solver_time_total_s; }},
      {"wall_time_s", "s", true, [](const TrialOutcome& o) { return o.wall_time_s; }},
  };
  return columns;
}

const std::vector<RecordField<guidance::CycleRecord>>& CycleFields() {
  using guidance::CycleRecord;
  static const std::vector<RecordField<CycleRecord>> fields = {
      {"cycle", nullptr, false, &CycleRecord::cycle},
      {"time_s", "s", false, &CycleRecord::time_s},
      {"reference_solve_s", "s", true, &CycleRecord::reference_solve_s},
      {"reference_iterations", nullptr, false, &CycleRecord::reference_iterations},
      {"reference_status", nullptr, false, &CycleRecord::reference_status},
      {"tracking_solve_s", "s", true, &CycleRecord::tracking_solve_s},
      {"tracking_iterations", nullptr, false, &CycleRecord::tracking_iterations},
      {"tracking_status", nullptr, false, &CycleRecord::tracking_status},
      {"fallback", nullptr, false, &CycleRecord::fallback},
      {"lift_estimate", "1", false, &CycleRecord::lift_estimate},
      {"drag_estimate", "1", false, &CycleRecord::drag_estimate},
  };
  return fields;
}

std::string InputUnits(const std::string& name) {
  if (EndsWith(name, "_m_s")) return "m/s";
  if (EndsWith(name, "_kg")) return "kg";
  if (EndsWith(name, "_m2")) return "m^2";
  if (EndsWith(name, "_deg")) return "deg";
  if (EndsWith(name, "_m")) return "m";
  if (EndsWith(name, "_s")) return "s";
  return "1";
}

double TrialRecord::Value(const std::string& column) const {
  if (column == "margin_min") {
    return std::min(
        {Value("margin_heat_rate"), Value("margin_dynamic_pressure"), Value("margin_normal_load")});
  }
  const auto& cols = TrialDoubleColumns();
  for (std::size_t i = 0; i < cols.size(); ++i) {
    if (column == cols[i].name) return values.at(i);
  }
  throw ApiError("TrialRecord::Value: unknown column '" + column + "'");
}

bool TrialRecord::IsTimingColumn(const std::string& column) {
  for (const DoubleColumn& c : TrialDoubleColumns()) {
    if (column == c.name) return c.timing;
  }
  for (const auto& f : CycleFields()) {
    if (column == f.name) return f.timing;
  }
  return false;
}

TrialRecord MakeRecord(std::int64_t trial_index, std::vector<double> inputs,
                       guidance::TrialOutcome&& o, bool keep_trajectory) {
  TrialRecord r;
  r.trial_index = trial_index;
  r.status = static_cast<std::int32_t>(o.status);
  r.failure_reason = std::move(o.failure_reason);
  r.values.reserve(TrialDoubleColumns().size());
  for (const DoubleColumn& c : TrialDoubleColumns()) r.values.push_back(c.of(o));
  r.solver_calls = o.solver_calls;
  r.solver_failures = o.solver_failures;
  r.inputs = std::move(inputs);
  r.cycles = std::move(o.cycles);
  if (keep_trajectory) r.trajectory = std::move(o.trajectory);
  return r;
}

std::string EncodeRecord(const TrialRecord& r) {
  ByteEncoder e;
  e.Put<std::uint32_t>(kPayloadVersion);
  PutFields(e, TrialFields(), r);
  e.PutDoubles(r.values);
  e.PutDoubles(r.inputs);
  e.Put<std::uint64_t>(r.cycles.size());
  for (const guidance::CycleRecord& c : r.cycles) PutFields(e, CycleFields(), c);
  e.Put<std::uint8_t>(r.trajectory ? 1 : 0);
  if (r.trajectory) {
    for (const plant::Trajectory::Column& col : r.trajectory->Columns()) e.PutDoubles(*col.values);
  }
  return e.Take();
}

TrialRecord DecodeRecord(const std::string& payload) {
  ByteDecoder d(payload);
  if (d.Get<std::uint32_t>() != kPayloadVersion) {
    throw std::runtime_error("journal record of an unknown version");
  }
  TrialRecord r;
  GetFields(d, TrialFields(), r);
  r.values = d.GetDoubles();
  if (r.values.size() != TrialDoubleColumns().size()) {
    throw std::runtime_error("journal record with a wrong number of columns");
  }
  r.inputs = d.GetDoubles();
  const auto cycles = d.Get<std::uint64_t>();
  if (cycles > d.remaining()) throw std::runtime_error("journal record too short");
  r.cycles.resize(cycles);
  for (guidance::CycleRecord& c : r.cycles) GetFields(d, CycleFields(), c);
  if (d.Get<std::uint8_t>() != 0) {
    plant::Trajectory t;
    for (std::vector<double>* col : t.ColumnData()) *col = d.GetDoubles();
    r.trajectory = std::move(t);
  }
  if (!d.done()) throw std::runtime_error("journal record with trailing bytes");
  return r;
}

nlohmann::json CycleJson(const guidance::CycleRecord& cycle) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& f : CycleFields()) {
    VisitField(f, cycle, [&](const auto& v) { j[f.name] = v; });
  }
  return j;
}

}  // namespace corridor::montecarlo
