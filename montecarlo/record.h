#pragma once
// One finished trial as the store keeps it, and its binary encoding.
//
// Each record is declared once, as a table of fields (name, unit, where the
// value lives): TrialFields() and TrialDoubleColumns() for a row of /trials,
// CycleFields() for a row of /cycles. The binary encoding, the store writer
// and reader (montecarlo/store.h) and the JSON of a cycle are driven by these
// tables, so a field added to a table appears everywhere at once. The
// journal the runner commits encoded records to is in montecarlo/journal.h.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "core/guidance/guidance.h"
#include "core/plant/trajectory.h"

namespace corridor::montecarlo {

// Where a field lives in a record of type R: a data member of one of the
// element types a store column can hold. A bool is stored as a uint8 (0 or 1).
template <class R>
using FieldMember =
    std::variant<std::int64_t R::*, std::int32_t R::*, double R::*, std::string R::*, bool R::*>;

// One field of a record of type R.
template <class R>
struct RecordField {
  const char* name;   // the store column's name and the JSON key
  const char* units;  // the column's `units` attribute, or nullptr for none
  bool timing;        // a timing, which legitimately differs between runs
  FieldMember<R> member;
};

// Calls `f` with the field's value in `record`: a reference of the member's
// type, const when `record` is const.
template <class R, class Record, class F>
void VisitField(const RecordField<R>& field, Record& record, F&& f) {
  std::visit([&](auto member) { f(record.*member); }, field.member);
}

struct TrialRecord;

// A double column of /trials: its value in a trial's `values`, in this
// table's order, is taken from the flown trial's outcome by `of`.
struct DoubleColumn {
  const char* name;
  const char* units;
  bool timing;
  double (*of)(const guidance::TrialOutcome& outcome);
};

// The non-double fields of a /trials row, in encoding order.
const std::vector<RecordField<TrialRecord>>& TrialFields();
// The double columns of /trials, in `TrialRecord::values` order.
const std::vector<DoubleColumn>& TrialDoubleColumns();
// The fields of a /cycles row (the row's owner, /cycles/trial_index, is the
// trial's index and not a field of the cycle), in encoding order.
const std::vector<RecordField<guidance::CycleRecord>>& CycleFields();

// The unit of a /trials/inputs column from its name's suffix ("m", "deg",
// "m/s", ...; "1" for multipliers and other dimensionless inputs).
std::string InputUnits(const std::string& name);

struct TrialRecord {
  std::int64_t trial_index = 0;
  std::int32_t status = 0;
  std::string failure_reason;
  std::vector<double> values;  // TrialDoubleColumns() order
  std::int32_t solver_calls = 0;
  std::int32_t solver_failures = 0;
  std::vector<double> inputs;  // DispersionSet::InputNames() order
  std::vector<guidance::CycleRecord> cycles;
  std::optional<plant::Trajectory> trajectory;

  // The value of a double column by name, or of "margin_min" (the smallest
  // margin). ApiError for an unknown name.
  double Value(const std::string& column) const;
  // True for the timing columns of /trials and /cycles (the fields whose
  // `timing` flag is set), which legitimately differ between runs.
  static bool IsTimingColumn(const std::string& column);
};

// The record of a flown trial. `keep_trajectory` moves the outcome's
// trajectory into the record; otherwise it is dropped.
TrialRecord MakeRecord(std::int64_t trial_index, std::vector<double> inputs,
                       guidance::TrialOutcome&& outcome, bool keep_trajectory);

// The version of the binary payloads (records and the journal header). A
// reader refuses a payload of another version.
// 3: encoded in table order; 4: the trial record gained termination_code;
// 5: the journal header gained the mission's data files; 6: the cycle
// record gained lift_estimate and drag_estimate. Any change to the record
// tables (TrialFields, TrialDoubleColumns, CycleFields) needs a new version.
inline constexpr std::uint32_t kPayloadVersion = 6;

// Binary payload of a record, in the machine's native byte order, and its
// inverse. Decode throws std::runtime_error for a malformed payload.
std::string EncodeRecord(const TrialRecord& record);
TrialRecord DecodeRecord(const std::string& payload);

// A cycle as a JSON object keyed by the CycleFields() names (`fallback` is a
// JSON boolean).
nlohmann::json CycleJson(const guidance::CycleRecord& cycle);

}  // namespace corridor::montecarlo
