#include "montecarlo/record.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <type_traits>

#include "core/common/error.h"

namespace corridor::montecarlo {
namespace {

constexpr std::uint32_t kMagic = 0x43524a31u;
constexpr std::uint32_t kPayloadVersion = 2;  // 2: the lift-up columns

std::uint64_t Fnv1a(const std::string& bytes) {
  std::uint64_t h = 1469598103934665603ull;
  for (const char c : bytes) {
    h ^= static_cast<std::uint8_t>(c);
    h *= 1099511628211ull;
  }
  return h;
}

// Appends plain values and strings to a byte buffer.
class Encoder {
 public:
  template <class T>
  void Put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto* p = reinterpret_cast<const char*>(&v);
    out_.append(p, sizeof(T));
  }
  void PutString(const std::string& s) {
    Put<std::uint64_t>(s.size());
    out_.append(s);
  }
  void PutDoubles(const std::vector<double>& v) {
    Put<std::uint64_t>(v.size());
    out_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(double));
  }
  std::string Take() { return std::move(out_); }

 private:
  std::string out_;
};

// Reads back what Encoder wrote; throws on a short buffer.
class Decoder {
 public:
  explicit Decoder(const std::string& in) : in_(in) {}
  template <class T>
  T Get() {
    static_assert(std::is_trivially_copyable_v<T>);
    Need(sizeof(T));
    T v;
    std::memcpy(&v, in_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  std::string GetString() {
    const auto n = Get<std::uint64_t>();
    Need(n);
    std::string s = in_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  std::vector<double> GetDoubles() {
    const auto n = Get<std::uint64_t>();
    if (n > (in_.size() - pos_) / sizeof(double))
      throw std::runtime_error("journal record too short");
    std::vector<double> v(n);
    std::memcpy(v.data(), in_.data() + pos_, n * sizeof(double));
    pos_ += n * sizeof(double);
    return v;
  }
  bool done() const { return pos_ == in_.size(); }

 private:
  void Need(std::uint64_t n) const {
    if (n > in_.size() - pos_) throw std::runtime_error("journal record too short");
  }
  const std::string& in_;
  std::size_t pos_ = 0;
};

std::vector<std::vector<double>*> TrajectoryColumns(plant::Trajectory& t) {
  return {&t.time_s,          &t.altitude_m,      &t.longitude_deg,       &t.latitude_deg,
          &t.speed_m_s,       &t.flight_path_deg, &t.heading_deg,         &t.bank_deg,
          &t.bank_rate_deg_s, &t.heat_rate_W_m2,  &t.dynamic_pressure_Pa, &t.normal_load_g};
}

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

void WriteAll(int fd, const char* data, std::size_t n, const std::string& path) {
  while (n > 0) {
    const ssize_t w = ::write(fd, data, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(
          fmt::format("cannot write the journal '{}': {}", path, std::strerror(errno)));
    }
    data += w;
    n -= static_cast<std::size_t>(w);
  }
}

}  // namespace

const std::vector<DoubleColumn>& TrialDoubleColumns() {
  static const std::vector<DoubleColumn> columns = {
      {"final_time_s", "s"},
      {"final_altitude_m", "m"},
      {"final_longitude_deg", "deg"},
      {"final_latitude_deg", "deg"},
      {"final_speed_m_s", "m/s"},
      {"final_flight_path_deg", "deg"},
      {"final_heading_deg", "deg"},
      {"miss_distance_m", "m"},
      {"altitude_error_m", "m"},
      {"flight_path_error_deg", "deg"},
      {"heading_error_deg", "deg"},
      {"peak_heat_rate_W_m2", "W/m^2"},
      {"peak_dynamic_pressure_Pa", "Pa"},
      {"peak_normal_load_g", "g"},
      {"heat_load_J_m2", "J/m^2"},
      {"margin_heat_rate", "1"},
      {"margin_dynamic_pressure", "1"},
      {"margin_normal_load", "1"},
      {"lift_up_margin_heat_rate", "1"},
      {"lift_up_range_margin_m", "m"},
      {"solver_time_max_s", "s"},
      {"solver_time_total_s", "s"},
      {"wall_time_s", "s"},
  };
  return columns;
}

std::string InputUnits(const std::string& name) {
  if (EndsWith(name, "_m_s")) return "m/s";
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
  return column == "wall_time_s" || column == "solver_time_max_s" ||
         column == "solver_time_total_s" || column == "reference_solve_s" ||
         column == "tracking_solve_s";
}

TrialRecord MakeRecord(std::int64_t trial_index, std::vector<double> inputs,
                       guidance::TrialOutcome&& o, bool keep_trajectory) {
  TrialRecord r;
  r.trial_index = trial_index;
  r.status = static_cast<std::int32_t>(o.status);
  r.failure_reason = std::move(o.failure_reason);
  const mission::FlightReport& rep = o.report;
  const plant::FlightState& f = rep.flight.final_state;
  r.values = {f.time_s,
              f.altitude_m,
              f.longitude_deg,
              f.latitude_deg,
              f.speed_m_s,
              f.flight_path_deg,
              f.heading_deg,
              rep.miss_distance_m,
              rep.altitude_error_m,
              rep.flight_path_error_deg,
              rep.heading_error_deg,
              rep.flight.heat_rate_W_m2.value,
              rep.flight.dynamic_pressure_Pa.value,
              rep.flight.normal_load_g.value,
              rep.flight.heat_load_J_m2,
              rep.margin_heat_rate,
              rep.margin_dynamic_pressure,
              rep.margin_normal_load,
              o.lift_up.margin_heat_rate,
              o.lift_up.range_margin_m,
              o.solver_time_max_s,
              o.solver_time_total_s,
              o.wall_time_s};
  r.solver_calls = o.solver_calls;
  r.solver_failures = o.solver_failures;
  r.inputs = std::move(inputs);
  r.cycles = std::move(o.cycles);
  if (keep_trajectory) r.trajectory = std::move(o.trajectory);
  return r;
}

std::string EncodeRecord(const TrialRecord& r) {
  Encoder e;
  e.Put<std::uint32_t>(kPayloadVersion);
  e.Put<std::int64_t>(r.trial_index);
  e.Put<std::int32_t>(r.status);
  e.PutString(r.failure_reason);
  e.PutDoubles(r.values);
  e.Put<std::int32_t>(r.solver_calls);
  e.Put<std::int32_t>(r.solver_failures);
  e.PutDoubles(r.inputs);
  e.Put<std::uint64_t>(r.cycles.size());
  for (const guidance::CycleRecord& c : r.cycles) {
    e.Put<std::int32_t>(c.cycle);
    e.Put<double>(c.time_s);
    e.Put<double>(c.reference_solve_s);
    e.Put<std::int32_t>(c.reference_iterations);
    e.PutString(c.reference_status);
    e.Put<double>(c.tracking_solve_s);
    e.Put<std::int32_t>(c.tracking_iterations);
    e.PutString(c.tracking_status);
    e.Put<std::uint8_t>(c.fallback ? 1 : 0);
  }
  e.Put<std::uint8_t>(r.trajectory ? 1 : 0);
  if (r.trajectory) {
    plant::Trajectory t = *r.trajectory;
    for (std::vector<double>* col : TrajectoryColumns(t)) e.PutDoubles(*col);
  }
  return e.Take();
}

TrialRecord DecodeRecord(const std::string& payload) {
  Decoder d(payload);
  if (d.Get<std::uint32_t>() != kPayloadVersion) {
    throw std::runtime_error("journal record of an unknown version");
  }
  TrialRecord r;
  r.trial_index = d.Get<std::int64_t>();
  r.status = d.Get<std::int32_t>();
  r.failure_reason = d.GetString();
  r.values = d.GetDoubles();
  if (r.values.size() != TrialDoubleColumns().size()) {
    throw std::runtime_error("journal record with a wrong number of columns");
  }
  r.solver_calls = d.Get<std::int32_t>();
  r.solver_failures = d.Get<std::int32_t>();
  r.inputs = d.GetDoubles();
  const auto cycles = d.Get<std::uint64_t>();
  if (cycles > payload.size()) throw std::runtime_error("journal record too short");
  r.cycles.resize(cycles);
  for (guidance::CycleRecord& c : r.cycles) {
    c.cycle = d.Get<std::int32_t>();
    c.time_s = d.Get<double>();
    c.reference_solve_s = d.Get<double>();
    c.reference_iterations = d.Get<std::int32_t>();
    c.reference_status = d.GetString();
    c.tracking_solve_s = d.Get<double>();
    c.tracking_iterations = d.Get<std::int32_t>();
    c.tracking_status = d.GetString();
    c.fallback = d.Get<std::uint8_t>() != 0;
  }
  if (d.Get<std::uint8_t>() != 0) {
    plant::Trajectory t;
    for (std::vector<double>* col : TrajectoryColumns(t)) *col = d.GetDoubles();
    r.trajectory = std::move(t);
  }
  if (!d.done()) throw std::runtime_error("journal record with trailing bytes");
  return r;
}

std::string FrameRecord(RecordKind kind, const std::string& payload) {
  Encoder e;
  e.Put<std::uint32_t>(kMagic);
  e.Put<std::uint32_t>(static_cast<std::uint32_t>(kind));
  e.Put<std::uint64_t>(payload.size());
  std::string out = e.Take();
  out += payload;
  Encoder tail;
  tail.Put<std::uint64_t>(Fnv1a(payload));
  out += tail.Take();
  return out;
}

std::string EncodeHeader(const JournalHeader& h) {
  Encoder e;
  e.Put<std::uint32_t>(kPayloadVersion);
  e.Put<std::uint64_t>(h.seed);
  e.Put<std::int64_t>(h.trials_planned);
  e.PutString(h.created_utc);
  e.PutString(h.config_yaml);
  e.PutString(h.mission_yaml);
  return e.Take();
}

JournalReader::JournalReader(const std::string& path) : path_(path) {
  fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd_ < 0) {
    throw InputError(path, 0, "",
                     fmt::format("cannot open the campaign journal: {}", std::strerror(errno)));
  }
  RecordKind kind{};
  std::string payload;
  if (!ReadFrame(kind, payload) || kind != RecordKind::kHeader) {
    throw InputError(path, 0, "", "the campaign journal has no intact header");
  }
  try {
    Decoder d(payload);
    if (d.Get<std::uint32_t>() != kPayloadVersion) throw std::runtime_error("version");
    header_.seed = d.Get<std::uint64_t>();
    header_.trials_planned = d.Get<std::int64_t>();
    header_.created_utc = d.GetString();
    header_.config_yaml = d.GetString();
    header_.mission_yaml = d.GetString();
  } catch (const std::runtime_error&) {
    throw InputError(path, 0, "", "the campaign journal's header is malformed");
  }
}

JournalReader::~JournalReader() {
  if (fd_ >= 0) ::close(fd_);
}

bool JournalReader::ReadFrame(RecordKind& kind, std::string& payload) {
  auto read_exact = [this](char* dst, std::size_t n) {
    while (n > 0) {
      const ssize_t r = ::read(fd_, dst, n);
      if (r < 0 && errno == EINTR) continue;
      if (r <= 0) return false;
      dst += r;
      n -= static_cast<std::size_t>(r);
    }
    return true;
  };
  char head[16];
  if (!read_exact(head, sizeof head)) return false;
  std::uint32_t magic = 0;
  std::uint32_t k = 0;
  std::uint64_t n = 0;
  std::memcpy(&magic, head, 4);
  std::memcpy(&k, head + 4, 4);
  std::memcpy(&n, head + 8, 8);
  if (magic != kMagic || n > (std::uint64_t{1} << 40)) return false;
  payload.resize(n);
  if (!read_exact(payload.data(), n)) return false;
  std::uint64_t hash = 0;
  if (!read_exact(reinterpret_cast<char*>(&hash), sizeof hash)) return false;
  if (hash != Fnv1a(payload)) return false;
  kind = static_cast<RecordKind>(k);
  valid_bytes_ += 16 + n + 8;
  return true;
}

std::optional<TrialRecord> JournalReader::Next() {
  RecordKind kind{};
  std::string payload;
  const std::uint64_t before = valid_bytes_;
  if (!ReadFrame(kind, payload)) return std::nullopt;
  if (kind != RecordKind::kTrial) {
    valid_bytes_ = before;
    return std::nullopt;
  }
  try {
    return DecodeRecord(payload);
  } catch (const std::runtime_error&) {
    valid_bytes_ = before;
    return std::nullopt;
  }
}

JournalWriter::JournalWriter(const std::string& path, const JournalHeader& header) : path_(path) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    throw std::runtime_error(
        fmt::format("cannot create the journal '{}': {}", path, std::strerror(errno)));
  }
  Write(FrameRecord(RecordKind::kHeader, EncodeHeader(header)));
  Sync();
}

JournalWriter::JournalWriter(const std::string& path, std::uint64_t append_at) : path_(path) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd_ < 0 || ::ftruncate(fd_, static_cast<off_t>(append_at)) != 0 ||
      ::lseek(fd_, static_cast<off_t>(append_at), SEEK_SET) < 0) {
    throw std::runtime_error(
        fmt::format("cannot reopen the journal '{}': {}", path, std::strerror(errno)));
  }
  size_ = append_at;
}

JournalWriter::~JournalWriter() {
  if (fd_ >= 0) ::close(fd_);
}

void JournalWriter::Write(const std::string& bytes) {
  WriteAll(fd_, bytes.data(), bytes.size(), path_);
  size_ += bytes.size();
}

void JournalWriter::Sync() {
  if (::fsync(fd_) != 0) {
    throw std::runtime_error(
        fmt::format("cannot sync the journal '{}': {}", path_, std::strerror(errno)));
  }
}

}  // namespace corridor::montecarlo
