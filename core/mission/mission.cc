#include "core/mission/mission.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "core/common/error.h"
#include "core/common/files.h"
#include "core/plant/settings_ranges.h"

namespace corridor::mission {
namespace {

constexpr double kHuge = 1e30;

models::Planet ParsePlanet(const ConfigNode& node) {
  node.ExpectOnly({"radius_m", "gravity_m_s2", "rotation_rate_rad_s"});
  models::Planet p;
  p.radius_m = node.GetDoubleIn("radius_m", 1e3, 1e9, p.radius_m);
  p.gravity_m_s2 = node.GetDoubleIn("gravity_m_s2", 1e-3, 1e3, p.gravity_m_s2);
  p.rotation_rate_rad_s =
      node.GetDoubleIn("rotation_rate_rad_s", -1e-2, 1e-2, p.rotation_rate_rad_s);
  return p;
}

// A file named in a mission, relative to the mission file's directory.
std::string MissionRelativePath(const ConfigNode& node, const std::string& name) {
  if (name.front() == '/') return name;
  const std::string& source = node.source();
  const std::size_t slash = source.find_last_of('/');
  return slash == std::string::npos ? name : source.substr(0, slash + 1) + name;
}

// Reads the CSV data files a mission names (`table: FILE`). A mission read
// from disk reads them relative to the mission file and records each text in
// Mission::data_files under the name the mission gives it; a mission rebuilt
// from stored copies (ParseMission's `stored_files`) reads only those copies.
class DataFileReader {
 public:
  DataFileReader(const std::map<std::string, std::string>* stored,
                 std::map<std::string, std::string>* record)
      : stored_(stored), record_(record) {}

  models::CsvTable Read(const ConfigNode& node, const std::string& key) const {
    const std::string name = node.GetString(key);
    if (name.empty()) node.FailAt(key, "expected a file name");
    std::string text;
    std::string source;
    if (stored_ != nullptr) {
      const auto it = stored_->find(name);
      if (it == stored_->end()) {
        node.FailAt(key,
                    fmt::format("a data file with a stored copy; the copies hold no '{}'", name));
      }
      text = it->second;
      source = fmt::format("{} (stored copy of '{}')", node.source(), name);
    } else {
      source = MissionRelativePath(node, name);
      text = ReadInputFile(source, "a CSV table");
    }
    models::CsvTable table = models::ParseCsvTable(text, source);
    (*record_)[name] = std::move(text);
    return table;
  }

 private:
  const std::map<std::string, std::string>* stored_;
  std::map<std::string, std::string>* record_;
};

// The angle-of-attack schedule table: columns (speed_m_s | mach), alpha_deg.
std::shared_ptr<const models::LinearTable1D> ReadAlphaSchedule(
    const models::CsvTable& t, models::AeroTables::ScheduleAxis* axis) {
  const std::string& path = t.source;
  const int a = t.Column("alpha_deg");
  const int v = t.Column("speed_m_s") >= 0 ? t.Column("speed_m_s") : t.Column("mach");
  if (t.header.size() != 2 || a < 0 || v < 0) {
    throw InputError(path, 0, "", "expected two columns: speed_m_s (or mach) and alpha_deg");
  }
  *axis = t.header[static_cast<std::size_t>(v)] == "mach"
              ? models::AeroTables::ScheduleAxis::kMach
              : models::AeroTables::ScheduleAxis::kSpeed;
  std::vector<double> x, y;
  for (const std::vector<double>& row : t.rows) {
    x.push_back(row[static_cast<std::size_t>(v)]);
    y.push_back(row[static_cast<std::size_t>(a)]);
  }
  models::ExpectIncreasing(
      t, x, t.lines, fmt::format("column {} '{}'", v + 1, t.header[static_cast<std::size_t>(v)]));
  return std::make_shared<const models::LinearTable1D>(std::move(x), std::move(y));
}

// An aerodynamic coefficient table entry: {table: FILE, scale: S}.
std::shared_ptr<const models::BilinearTable2D> ReadCoefficientTable(const ConfigNode& node,
                                                                    const DataFileReader& files,
                                                                    double* scale) {
  node.ExpectOnly({"table", "scale"});
  *scale = node.GetDoubleIn("scale", 1e-6, 1e6, 1.0);
  return std::make_shared<const models::BilinearTable2D>(
      models::GridTableOf(files.Read(node, "table"), "mach", "alpha_deg"));
}

models::AeroModel ParseAeroTables(const ConfigNode& node, const DataFileReader& files) {
  const ConfigNode aoa = node.Child("angle_of_attack");
  aoa.ExpectOnly({"table"});
  models::AeroTables t;
  const models::CsvTable schedule = files.Read(aoa, "table");
  t.alpha_schedule = ReadAlphaSchedule(schedule, &t.schedule_axis);
  t.lift = ReadCoefficientTable(node.Child("lift_coefficient"), files, &t.lift_scale);
  if (!node.Child("drag_coefficient").IsMap()) {
    node.FailAt("drag_coefficient", "expected {table: FILE} like lift_coefficient");
  }
  t.drag = ReadCoefficientTable(node.Child("drag_coefficient"), files, &t.drag_scale);
  // The schedule must stay inside both tables' alpha range.
  const std::vector<double>& alpha = t.alpha_schedule->y();
  const auto [lo, hi] = std::minmax_element(alpha.begin(), alpha.end());
  for (const auto* table : {t.lift.get(), t.drag.get()}) {
    if (*lo < table->y().front() || *hi > table->y().back()) {
      throw InputError(schedule.source, 0, "alpha_deg",
                       fmt::format("the schedule reaches [{:g}, {:g}] deg, outside the aero "
                                   "tables' angle-of-attack range [{:g}, {:g}] deg",
                                   *lo, *hi, table->y().front(), table->y().back()));
    }
  }
  return models::AeroModel(std::move(t));
}

models::Vehicle ParseVehicle(const ConfigNode& node, const DataFileReader& files) {
  node.ExpectOnly({"mass_kg", "reference_area_m2", "nose_radius_m", "angle_of_attack",
                   "lift_coefficient", "drag_coefficient"});
  models::Vehicle v;
  v.mass_kg = node.GetDoubleIn("mass_kg", 1e-3, 1e9);
  v.reference_area_m2 = node.GetDoubleIn("reference_area_m2", 1e-6, 1e6);
  if (node.Has("nose_radius_m")) v.nose_radius_m = node.GetDoubleIn("nose_radius_m", 1e-4, 1e3);
  if (node.Has("lift_coefficient") && node.Child("lift_coefficient").IsMap()) {
    v.aero = ParseAeroTables(node, files);
    return v;
  }
  models::AeroModelParameters a;
  if (auto aoa = node.OptionalChild("angle_of_attack")) {
    aoa->ExpectOnly({"alpha_max_deg", "switch_speed_m_s", "slope_deg", "speed_scale_m_s"});
    a.alpha_max_deg = aoa->GetDoubleIn("alpha_max_deg", -90.0, 90.0, a.alpha_max_deg);
    a.switch_speed_m_s = aoa->GetDoubleIn("switch_speed_m_s", 0.0, 2e4, a.switch_speed_m_s);
    a.alpha_slope_deg = aoa->GetDoubleIn("slope_deg", -90.0, 90.0, a.alpha_slope_deg);
    a.speed_scale_m_s = aoa->GetDoubleIn("speed_scale_m_s", 1e-3, 1e5, a.speed_scale_m_s);
  }
  auto read3 = [&](const char* key, double* out) {
    if (!node.Has(key)) return;
    const ConfigNode list = node.Child(key);
    if (list.IsMap()) list.Fail("a table here needs lift_coefficient as a table too");
    const std::vector<double> values = list.AsDoubleList();
    if (values.size() != 3)
      list.Fail(fmt::format("expected a list of 3 numbers, found {}", values.size()));
    for (std::size_t i = 0; i < 3; ++i) out[i] = values[i];
  };
  read3("lift_coefficient", a.lift);
  read3("drag_coefficient", a.drag);
  v.aero = models::AeroModel(a);
  return v;
}

models::GasProperties ParseGas(const ConfigNode& node) {
  models::GasProperties g;
  g.gas_constant_J_kg_K = node.GetDoubleIn("gas_constant_J_kg_K", 1.0, 1e5, g.gas_constant_J_kg_K);
  g.heat_capacity_ratio =
      node.GetDoubleIn("heat_capacity_ratio", 1.0001, 2.0, g.heat_capacity_ratio);
  return g;
}

std::shared_ptr<const models::AtmosphereModel> ParseAtmosphere(const ConfigNode& node,
                                                               const models::Planet& planet,
                                                               const DataFileReader& files) {
  const std::string model = node.GetEnum("model", {"us76", "exponential", "table"});
  if (model == "us76") {
    node.ExpectOnly({"model"});
    return models::MakeUs76Atmosphere();
  }
  if (model == "table") {
    node.ExpectOnly({"model", "table", "gas_constant_J_kg_K", "heat_capacity_ratio"});
    return models::TableAtmosphereOf(files.Read(node, "table"), ParseGas(node));
  }
  node.ExpectOnly({"model", "density0_kg_m3", "scale_height_m", "temperature_K",
                   "gas_constant_J_kg_K", "heat_capacity_ratio"});
  const models::GasProperties gas = ParseGas(node);
  const double scale_height_m = node.GetDoubleIn("scale_height_m", 1.0, 1e6);
  // Default: the isothermal temperature whose hydrostatic scale height is hs.
  const double temperature_K = node.GetDoubleIn(
      "temperature_K", 1.0, 1e5, planet.gravity_m_s2 * scale_height_m / gas.gas_constant_J_kg_K);
  return models::MakeExponentialAtmosphere(node.GetDoubleIn("density0_kg_m3", 1e-12, 1e3),
                                           scale_height_m, temperature_K, gas);
}

// `heat_rate_coefficient: kQ` (the benchmark's n = 0.5, m = 3.15) or a
// `heat_rate:` block (power-law or sutton-graves); not both.
void ParseHeatRate(const ConfigNode& root, const models::Vehicle& vehicle,
                   models::EntryModelConfig* model, std::optional<double>* sutton_graves_k,
                   bool* power_law) {
  if (!root.Has("heat_rate")) {
    model->heat_rate_coefficient = root.GetDoubleIn("heat_rate_coefficient", 1e-12, 1.0, 1.65e-4);
    return;
  }
  if (root.Has("heat_rate_coefficient")) {
    root.FailAt("heat_rate_coefficient",
                "give either heat_rate_coefficient or heat_rate, not both");
  }
  const ConfigNode node = root.Child("heat_rate");
  const std::string form = node.GetEnum("model", {"power-law", "sutton-graves"});
  if (form == "power-law") {
    node.ExpectOnly({"model", "coefficient", "density_exponent", "speed_exponent"});
    model->heat_rate_coefficient = node.GetDoubleIn("coefficient", 1e-30, 1e10);
    model->heat_rate_density_exponent = node.GetDoubleIn("density_exponent", 0.01, 2.0, 0.5);
    model->heat_rate_speed_exponent = node.GetDoubleIn("speed_exponent", 0.1, 10.0, 3.15);
    *power_law = true;
    return;
  }
  node.ExpectOnly({"model", "planet_constant"});
  if (!(vehicle.nose_radius_m > 0.0)) {
    node.FailAt("model", "sutton-graves needs vehicle.nose_radius_m");
  }
  const double k = node.GetDoubleIn("planet_constant", 1e-12, 1.0);
  *sutton_graves_k = k;
  model->heat_rate_coefficient = k / std::sqrt(vehicle.nose_radius_m);
  model->heat_rate_density_exponent = 0.5;
  model->heat_rate_speed_exponent = 3.0;
}

plant::FlightState ParseEntry(const ConfigNode& node) {
  node.ExpectOnly({"altitude_m", "longitude_deg", "latitude_deg", "speed_m_s", "flight_path_deg",
                   "heading_deg", "bank_deg"});
  plant::FlightState s;
  s.altitude_m = node.GetDoubleIn("altitude_m", 0.0, 1e6);
  s.longitude_deg = node.GetDoubleIn("longitude_deg", -360.0, 360.0);
  s.latitude_deg = node.GetDoubleIn("latitude_deg", -89.0, 89.0);
  s.speed_m_s = node.GetDoubleIn("speed_m_s", 1.0, 2e4);
  s.flight_path_deg = node.GetDoubleIn("flight_path_deg", -89.0, 89.0);
  s.heading_deg = node.GetDoubleIn("heading_deg", -360.0, 360.0);
  s.bank_deg = node.GetDoubleIn("bank_deg", -180.0, 180.0, 0.0);
  return s;
}

Target ParseTarget(const ConfigNode& node) {
  node.ExpectOnly(
      {"altitude_m", "longitude_deg", "latitude_deg", "flight_path_deg", "heading_deg"});
  Target t;
  t.altitude_m = node.GetDoubleIn("altitude_m", 0.0, 1e6);
  t.longitude_deg = node.GetDoubleIn("longitude_deg", -360.0, 360.0);
  t.latitude_deg = node.GetDoubleIn("latitude_deg", -89.0, 89.0);
  t.flight_path_deg = node.GetDoubleIn("flight_path_deg", -89.0, 89.0);
  t.heading_deg = node.GetDoubleIn("heading_deg", -360.0, 360.0);
  return t;
}

Limits ParseLimits(const ConfigNode& node) {
  node.ExpectOnly({"heat_rate_W_m2", "dynamic_pressure_Pa", "normal_load_g", "bank_max_deg",
                   "bank_rate_max_deg_s", "bank_acceleration_max_deg_s2"});
  Limits l;
  l.heat_rate_W_m2 = node.GetDoubleIn("heat_rate_W_m2", 1.0, kHuge);
  l.dynamic_pressure_Pa = node.GetDoubleIn("dynamic_pressure_Pa", 1.0, kHuge);
  l.normal_load_g = node.GetDoubleIn("normal_load_g", 1e-3, 1e3);
  l.bank_max_deg = node.GetDoubleIn("bank_max_deg", 1.0, 180.0);
  l.bank_rate_max_deg_s = node.GetDoubleIn("bank_rate_max_deg_s", 1e-3, 1e3);
  if (node.Has("bank_acceleration_max_deg_s2")) {
    l.bank_acceleration_max_deg_s2 = node.GetDoubleIn("bank_acceleration_max_deg_s2", 1e-3, 1e4);
  }
  return l;
}

plant::PlantOptions ParsePlant(const ConfigNode& node, const Limits& limits) {
  std::vector<std::string> keys = {"method"};
  for (const plant::PlantRealSetting& d : plant::PlantRealSettings()) keys.emplace_back(d.key);
  for (const plant::PlantIntegerSetting& d : plant::PlantIntegerSettings())
    keys.emplace_back(d.key);
  for (const plant::PlantOptionalSetting& d : plant::PlantOptionalSettings())
    keys.emplace_back(d.key);
  node.ExpectOnly(keys);
  plant::PlantOptions o;
  o.bank_rate_limit_deg_s = limits.bank_rate_max_deg_s;
  o.method = node.GetEnum("method", {"bdf", "adams"}, "bdf") == "bdf"
                 ? plant::IntegrationMethod::kBdf
                 : plant::IntegrationMethod::kAdams;
  for (const plant::PlantRealSetting& d : plant::PlantRealSettings()) ReadSetting(node, d, o);
  for (const plant::PlantIntegerSetting& d : plant::PlantIntegerSettings()) ReadSetting(node, d, o);
  for (const plant::PlantOptionalSetting& d : plant::PlantOptionalSettings())
    ReadSetting(node, d, o);
  return o;
}

// The flight time and the terminal event (issue 18): `flight_time_s` is a
// number (fixed) or {min, max, guess} (free); `terminal` is
// {condition, <level key>, max_time_s}. Fills m.flight_time_s,
// m.flight_time_bounds, m.terminal and m.plant.terminal.
void ParseFlightTimeAndTerminal(const ConfigNode& root, Mission& m) {
  constexpr double kMinTime_s = 1.0, kMaxTime_s = 1e5;
  const ConfigNode ft = root.Child("flight_time_s");
  if (ft.IsMap()) {
    ft.ExpectOnly({"min", "max", "guess"});
    FlightTimeBounds b;
    b.min_s = ft.GetDoubleIn("min", kMinTime_s, kMaxTime_s);
    b.max_s = ft.GetDoubleIn("max", kMinTime_s, kMaxTime_s);
    if (!(b.max_s >= b.min_s)) ft.FailAt("max", fmt::format("must be >= min ({:g})", b.min_s));
    b.guess_s = ft.GetDoubleIn("guess", b.min_s, b.max_s, 0.5 * (b.min_s + b.max_s));
    m.flight_time_s = b.guess_s;
    m.flight_time_bounds = b;
  } else {
    m.flight_time_s = root.GetDoubleIn("flight_time_s", kMinTime_s, kMaxTime_s);
  }
  if (root.Has("terminal")) {
    const ConfigNode t = root.Child("terminal");
    const std::string condition = t.GetEnum("condition", {"altitude", "speed", "energy"});
    Terminal term;
    const char* level_key = "altitude_m";
    if (condition == "altitude") {
      term.condition = {plant::TerminalQuantity::kAltitude, 0.0};
      term.condition.level = t.GetDoubleIn("altitude_m", 0.0, 1e6);
    } else if (condition == "speed") {
      level_key = "speed_m_s";
      term.condition = {plant::TerminalQuantity::kSpeed, 0.0};
      term.condition.level = t.GetDoubleIn("speed_m_s", 1.0, 2e4);
    } else {
      level_key = "energy_J_kg";
      term.condition = {plant::TerminalQuantity::kEnergy, 0.0};
      term.condition.level = t.GetDoubleIn("energy_J_kg", 0.0, 1e9);
    }
    t.ExpectOnly({"condition", level_key, "max_time_s"});
    const double latest = m.flight_time_bounds ? m.flight_time_bounds->max_s : m.flight_time_s;
    term.max_time_s = t.GetDoubleIn("max_time_s", latest, kMaxTime_s);
    m.terminal = term;
    m.plant.terminal = term.condition;
  } else if (m.flight_time_bounds) {
    ft.Fail(
        "a free flight time ({min, max}) needs a terminal event: add "
        "terminal: {condition: altitude | speed | energy, <level>, max_time_s}");
  }
}

}  // namespace

Mission ParseMission(const ConfigNode& root, const std::string& text,
                     const std::map<std::string, std::string>* stored_files) {
  root.ExpectOnly({"name", "description", "planet", "vehicle", "atmosphere",
                   "heat_rate_coefficient", "heat_rate", "entry", "target", "flight_time_s",
                   "terminal", "limits", "plant", "optimizer", "guidance"});
  Mission m;
  m.source = root.source();
  m.text = text;
  const DataFileReader files(stored_files, &m.data_files);
  m.name = root.GetString("name");
  if (root.Has("planet")) m.model.planet = ParsePlanet(root.Child("planet"));
  m.model.vehicle = ParseVehicle(root.Child("vehicle"), files);
  m.model.atmosphere = ParseAtmosphere(root.Child("atmosphere"), m.model.planet, files);
  ParseHeatRate(root, m.model.vehicle, &m.model, &m.sutton_graves_constant, &m.heat_rate_power_law);
  m.entry = ParseEntry(root.Child("entry"));
  m.target = ParseTarget(root.Child("target"));
  m.limits = ParseLimits(root.Child("limits"));
  m.plant =
      root.Has("plant")
          ? ParsePlant(root.Child("plant"), m.limits)
          : ParsePlant(ConfigNode(YAML::Node(YAML::NodeType::Map), m.source, "plant"), m.limits);
  ParseFlightTimeAndTerminal(root, m);
  if (const std::optional<ConfigNode> optimizer = root.OptionalChild("optimizer")) {
    optimizer->ExpectMap();
  }
  if (const std::optional<ConfigNode> guidance = root.OptionalChild("guidance")) {
    guidance->ExpectMap();
  }
  if (m.target.altitude_m >= m.entry.altitude_m) {
    root.Child("target").FailAt("altitude_m",
                                "the target altitude must be below the entry altitude");
  }
  if (std::abs(m.entry.bank_deg) > m.limits.bank_max_deg) {
    root.Child("entry").FailAt(
        "bank_deg",
        fmt::format("must lie within +-limits.bank_max_deg ({:g})", m.limits.bank_max_deg));
  }
  return m;
}

Mission LoadMission(const std::string& path) {
  const std::string text = ReadInputFile(path, "a mission file");
  return ParseMission(ConfigNode::LoadString(text, path), text);
}

std::vector<QuantityInfo> DispersibleQuantities(const Mission& mission) {
  const models::Vehicle& v = mission.model.vehicle;
  const plant::FlightState& e = mission.entry;
  std::vector<QuantityInfo> q = {
      {"entry.altitude_m", e.altitude_m, false},
      {"entry.flight_path_deg", e.flight_path_deg, false},
      {"entry.heading_deg", e.heading_deg, false},
      {"entry.latitude_deg", e.latitude_deg, false},
      {"entry.longitude_deg", e.longitude_deg, false},
      {"entry.speed_m_s", e.speed_m_s, true},
      {"plant.actuator_time_constant_s", mission.plant.actuator_time_constant_s, true},
      {"vehicle.mass_kg", v.mass_kg, true},
      {"vehicle.reference_area_m2", v.reference_area_m2, true},
  };
  if (const models::AeroTables* t = v.aero.tables()) {
    q.push_back({"vehicle.drag_coefficient.scale", t->drag_scale, true});
    q.push_back({"vehicle.lift_coefficient.scale", t->lift_scale, true});
  }
  if (mission.sutton_graves_constant) {
    q.push_back({"heat_rate.planet_constant", *mission.sutton_graves_constant, true});
    q.push_back({"vehicle.nose_radius_m", v.nose_radius_m, true});
  } else if (mission.heat_rate_power_law) {
    q.push_back({"heat_rate.coefficient", mission.model.heat_rate_coefficient, true});
  } else {
    q.push_back({"heat_rate_coefficient", mission.model.heat_rate_coefficient, true});
  }
  std::sort(q.begin(), q.end(),
            [](const QuantityInfo& a, const QuantityInfo& b) { return a.path < b.path; });
  return q;
}

std::optional<QuantityInfo> FindQuantity(const Mission& mission, const std::string& path) {
  for (const QuantityInfo& q : DispersibleQuantities(mission)) {
    if (q.path == path) return q;
  }
  return std::nullopt;
}

std::string WhyNotDispersible(const Mission& mission, const std::string& path) {
  std::string list;
  for (const QuantityInfo& q : DispersibleQuantities(mission)) {
    list += (list.empty() ? "" : ", ") + q.path;
  }
  std::string why =
      fmt::format("the mission {} has no numeric quantity '{}'", mission.source, path);
  try {
    YAML::Node node = YAML::Load(mission.text);
    bool found = true;
    std::size_t start = 0;
    while (found) {
      const std::size_t dot = path.find('.', start);
      const std::string key =
          path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
      if (!node.IsMap() || !node[key]) {
        found = false;
        break;
      }
      node = node[key];
      if (dot == std::string::npos) break;
      start = dot + 1;
    }
    if (found) {
      double ignored = 0.0;
      const bool numeric = node.IsScalar() && YAML::convert<double>::decode(node, ignored);
      why = numeric ? fmt::format("'{}' is a number in the mission {} but cannot be dispersed",
                                  path, mission.source)
                    : fmt::format("'{}' in the mission {} is not a number", path, mission.source);
    }
  } catch (const YAML::Exception&) {
    // The text parsed once already; keep the plain message.
  }
  return why + "; dispersible mission quantities: " + list;
}

void SetQuantity(Mission& mission, const std::string& path, double value) {
  if (!FindQuantity(mission, path)) {
    throw ApiError(fmt::format("SetQuantity: '{}' is not a dispersible mission quantity", path));
  }
  models::Vehicle& v = mission.model.vehicle;
  plant::FlightState& e = mission.entry;
  const std::pair<const char*, double*> fields[] = {
      {"entry.altitude_m", &e.altitude_m},
      {"entry.flight_path_deg", &e.flight_path_deg},
      {"entry.heading_deg", &e.heading_deg},
      {"entry.latitude_deg", &e.latitude_deg},
      {"entry.longitude_deg", &e.longitude_deg},
      {"entry.speed_m_s", &e.speed_m_s},
      {"plant.actuator_time_constant_s", &mission.plant.actuator_time_constant_s},
      {"vehicle.mass_kg", &v.mass_kg},
      {"vehicle.reference_area_m2", &v.reference_area_m2},
      {"vehicle.nose_radius_m", &v.nose_radius_m},
      {"heat_rate_coefficient", &mission.model.heat_rate_coefficient},
      {"heat_rate.coefficient", &mission.model.heat_rate_coefficient},
  };
  for (const auto& [name, field] : fields) {
    if (path == name) *field = value;
  }
  if (path == "heat_rate.planet_constant") mission.sutton_graves_constant = value;
  if (mission.sutton_graves_constant) {
    mission.model.heat_rate_coefficient =
        *mission.sutton_graves_constant / std::sqrt(v.nose_radius_m);
  }
  if (path == "vehicle.lift_coefficient.scale" || path == "vehicle.drag_coefficient.scale") {
    models::AeroTables t = *v.aero.tables();
    (path == "vehicle.lift_coefficient.scale" ? t.lift_scale : t.drag_scale) = value;
    v.aero = models::AeroModel(std::move(t));
  }
}

TrueVehicle CompareToNominal(const Mission& nominal, const Mission& truth) {
  TrueVehicle t;
  t.entry = truth.entry;
  const models::Vehicle& a = nominal.model.vehicle;
  const models::Vehicle& b = truth.model.vehicle;
  const double force = (b.reference_area_m2 / b.mass_kg) / (a.reference_area_m2 / a.mass_kg);
  t.lift_multiplier = force;
  t.drag_multiplier = force;
  if (a.aero.tables() && b.aero.tables()) {
    t.lift_multiplier *= b.aero.tables()->lift_scale / a.aero.tables()->lift_scale;
    t.drag_multiplier *= b.aero.tables()->drag_scale / a.aero.tables()->drag_scale;
  }
  t.heat_rate_multiplier = truth.model.heat_rate_coefficient / nominal.model.heat_rate_coefficient;
  t.actuator_time_constant_multiplier =
      truth.plant.actuator_time_constant_s / nominal.plant.actuator_time_constant_s;
  return t;
}

double GreatCircleDistance_m(double radius_m, double lon1_deg, double lat1_deg, double lon2_deg,
                             double lat2_deg) {
  using models::kDegToRad;
  const double p1 = lat1_deg * kDegToRad, p2 = lat2_deg * kDegToRad;
  const double dp = p2 - p1, dl = (lon2_deg - lon1_deg) * kDegToRad;
  // Haversine: well conditioned for small distances.
  const double a = std::sin(dp / 2) * std::sin(dp / 2) +
                   std::cos(p1) * std::cos(p2) * std::sin(dl / 2) * std::sin(dl / 2);
  return 2.0 * radius_m * std::asin(std::min(1.0, std::sqrt(a)));
}

FlightReport Evaluate(const Mission& mission, const plant::FlightSummary& flight) {
  FlightReport r;
  r.flight = flight;
  const plant::FlightState& f = flight.final_state;
  r.miss_distance_m =
      GreatCircleDistance_m(mission.model.planet.radius_m, f.longitude_deg, f.latitude_deg,
                            mission.target.longitude_deg, mission.target.latitude_deg);
  r.altitude_error_m = f.altitude_m - mission.target.altitude_m;
  r.flight_path_error_deg = f.flight_path_deg - mission.target.flight_path_deg;
  r.heading_error_deg = std::remainder(f.heading_deg - mission.target.heading_deg, 360.0);
  r.margin_heat_rate = 1.0 - flight.heat_rate_W_m2.value / mission.limits.heat_rate_W_m2;
  r.margin_dynamic_pressure =
      1.0 - flight.dynamic_pressure_Pa.value / mission.limits.dynamic_pressure_Pa;
  r.margin_normal_load = 1.0 - flight.normal_load_g.value / mission.limits.normal_load_g;
  return r;
}

}  // namespace corridor::mission
