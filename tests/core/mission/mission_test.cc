// Tests of core/mission/mission.cc: the shipped benchmark mission, error
// messages for bad files, and the terminal metrics.
#include "core/mission/mission.h"

#include "core/models/table.h"
#include "core/plant/settings_ranges.h"
#include "tests/core/common/setting_range_walk.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>

namespace corridor::mission {
namespace {

const std::string kMissionPath =
    std::string(CORRIDOR_SOURCE_DIR) + "/configs/missions/rlv-entry.yaml";

std::string ReadShipped() {
  std::ifstream in(kMissionPath);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Parses `text` and returns the InputError message (empty when it parses).
std::string ErrorOf(const std::string& text) {
  try {
    ParseMission(ConfigNode::LoadString(text, "bad.yaml"), text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

TEST(Mission, ShippedBenchmarkMatchesTable51) {
  const Mission m = LoadMission(kMissionPath);
  EXPECT_EQ(m.name, "rlv-entry");
  EXPECT_DOUBLE_EQ(m.entry.altitude_m, 100000.0);
  EXPECT_DOUBLE_EQ(m.entry.speed_m_s, 7450.0);
  EXPECT_DOUBLE_EQ(m.entry.flight_path_deg, -0.5);
  EXPECT_DOUBLE_EQ(m.target.altitude_m, 25000.0);
  EXPECT_DOUBLE_EQ(m.target.longitude_deg, 12.0);
  EXPECT_DOUBLE_EQ(m.target.latitude_deg, 70.0);
  EXPECT_DOUBLE_EQ(m.target.flight_path_deg, -10.0);
  EXPECT_DOUBLE_EQ(m.target.heading_deg, 90.0);
  EXPECT_DOUBLE_EQ(m.flight_time_s, 1600.0);
  EXPECT_DOUBLE_EQ(m.limits.heat_rate_W_m2, 1.52e6);
  EXPECT_DOUBLE_EQ(m.limits.dynamic_pressure_Pa, 18000.0);
  EXPECT_DOUBLE_EQ(m.limits.normal_load_g, 2.5);
  EXPECT_DOUBLE_EQ(m.model.vehicle.mass_kg, 104305.0);
  EXPECT_DOUBLE_EQ(m.model.vehicle.reference_area_m2, 391.22);
  EXPECT_DOUBLE_EQ(m.model.heat_rate_coefficient, 1.65e-4);
  EXPECT_EQ(m.model.atmosphere->Describe(), "us76");
  EXPECT_DOUBLE_EQ(m.plant.bank_rate_limit_deg_s, 10.0);
  EXPECT_EQ(m.text, ReadShipped());
}

TEST(Mission, UnknownKeyIsRejectedWithLineAndField) {
  const std::string text =
      Replace(ReadShipped(), "  mass_kg: 104305.0", "  mass_kg: 104305.0\n  mas_kg: 1.0");
  const std::string error = ErrorOf(text);
  EXPECT_NE(error.find("bad.yaml:"), std::string::npos) << error;
  EXPECT_NE(error.find("vehicle.mas_kg"), std::string::npos) << error;
  EXPECT_NE(error.find("unknown key"), std::string::npos) << error;
  // The line number of the offending key.
  std::size_t line = 1;
  for (std::size_t i = 0; i < text.find("  mas_kg"); ++i) line += text[i] == '\n';
  EXPECT_NE(error.find("bad.yaml:" + std::to_string(line) + ":"), std::string::npos) << error;
}

TEST(Mission, MissingFieldIsRejected) {
  const std::string error = ErrorOf(Replace(ReadShipped(), "flight_time_s: 1600.0", ""));
  EXPECT_NE(error.find("flight_time_s"), std::string::npos) << error;
  EXPECT_NE(error.find("missing"), std::string::npos) << error;
}

TEST(Mission, OutOfRangeValueIsRejected) {
  const std::string error =
      ErrorOf(Replace(ReadShipped(), "  normal_load_g: 2.5", "  normal_load_g: -2.5"));
  EXPECT_NE(error.find("limits.normal_load_g"), std::string::npos) << error;
  EXPECT_NE(error.find("expected a number in"), std::string::npos) << error;
}

// Every numeric plant option has one range (core/plant/settings_ranges.h),
// which the mission's `plant:` parser and PlantOptions::Validate() both
// apply: each bound is accepted by both, a value just outside is refused by
// both with a message naming the key and the range.
TEST(Mission, PlantParserAndValidateShareEveryRange) {
  const std::string shipped = ReadShipped();
  const std::size_t begin = shipped.find("\nplant:\n");
  ASSERT_NE(begin, std::string::npos);
  const std::size_t end = shipped.find("\n\n", begin + 1);
  ASSERT_NE(end, std::string::npos);
  auto parse = [&](const std::string& key, const std::string& value) {
    const std::string text = shipped.substr(0, begin) +
                             fmt::format("\nplant:\n  {}: {}\n", key, value) +
                             shipped.substr(end + 1);
    return ParseMission(ConfigNode::LoadString(text, "m.yaml"), text).plant;
  };
  auto options = [](auto& o) -> auto& { return o; };
  using corridor::test::ExpectOneRangePerSetting;
  using plant::PlantOptions;
  ExpectOneRangePerSetting<PlantOptions>(plant::PlantRealSettings(), options, parse, "plant.");
  ExpectOneRangePerSetting<PlantOptions>(plant::PlantIntegerSettings(), options, parse, "plant.");
  ExpectOneRangePerSetting<PlantOptions>(plant::PlantOptionalSettings(), options, parse, "plant.");
}

TEST(Mission, WrongTypeIsRejected) {
  const std::string error =
      ErrorOf(Replace(ReadShipped(), "  speed_m_s: 7450.0", "  speed_m_s: fast"));
  EXPECT_NE(error.find("entry.speed_m_s"), std::string::npos) << error;
  EXPECT_NE(error.find("expected a number"), std::string::npos) << error;
}

TEST(Mission, BadEnumAndBadYaml) {
  EXPECT_NE(ErrorOf(Replace(ReadShipped(), "model: us76", "model: jacchia"))
                .find("expected one of us76, exponential"),
            std::string::npos);
  EXPECT_NE(ErrorOf("name: [unclosed\n").find("not valid YAML"), std::string::npos);
  try {
    LoadMission("/nonexistent/mission.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/mission.yaml"), std::string::npos);
  }
}

TEST(Mission, TargetAboveEntryIsRejected) {
  const std::string error =
      ErrorOf(Replace(ReadShipped(), "  altitude_m: 25000.0", "  altitude_m: 150000.0"));
  EXPECT_NE(error.find("target.altitude_m"), std::string::npos) << error;
}

TEST(Mission, GreatCircleDistance) {
  const double r = 6378e3;
  EXPECT_NEAR(GreatCircleDistance_m(r, 0, 0, 90, 0), r * M_PI / 2, 1e-6);
  EXPECT_NEAR(GreatCircleDistance_m(r, 10, 0, 10, 90), r * M_PI / 2, 1e-6);
  EXPECT_NEAR(GreatCircleDistance_m(r, 12, 70, 12, 70), 0.0, 1e-9);
  // 0.01 deg of latitude.
  EXPECT_NEAR(GreatCircleDistance_m(r, 12, 70, 12, 70.01), r * 0.01 * M_PI / 180, 1e-6);
}

TEST(Mission, MarginsAndErrors) {
  const Mission m = LoadMission(kMissionPath);
  plant::FlightSummary f;
  f.final_state.altitude_m = 25100.0;
  f.final_state.longitude_deg = 12.0;
  f.final_state.latitude_deg = 70.0;
  f.final_state.flight_path_deg = -9.5;
  f.final_state.heading_deg = 450.5;  // 90.5 unwrapped
  f.heat_rate_W_m2.value = 1.596e6;   // 5 % over
  f.dynamic_pressure_Pa.value = 9000.0;
  f.normal_load_g.value = 2.5;
  const FlightReport r = Evaluate(m, f);
  EXPECT_NEAR(r.margin_heat_rate, -0.05, 1e-12);
  EXPECT_NEAR(r.margin_dynamic_pressure, 0.5, 1e-12);
  EXPECT_NEAR(r.margin_normal_load, 0.0, 1e-12);
  EXPECT_NEAR(r.altitude_error_m, 100.0, 1e-9);
  EXPECT_NEAR(r.flight_path_error_deg, 0.5, 1e-12);
  EXPECT_NEAR(r.heading_error_deg, 0.5, 1e-9);
  EXPECT_NEAR(r.miss_distance_m, 0.0, 1e-6);
}

// ---------------------------------------------------------------------------
// Vehicle and environment from data, dispersible quantities.

const std::string kTablesPath =
    std::string(CORRIDOR_SOURCE_DIR) + "/configs/missions/rlv-entry-tables.yaml";

// Writes `text` to `name` in a temporary directory and returns its path.
std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

// The InputError of loading `text` as a mission file in the temporary
// directory (so that table paths resolve there); empty when it loads.
std::string LoadError(const std::string& text) {
  try {
    LoadMission(WriteTemp("mission.yaml", text));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Mission, TableRlvMatchesPolynomialRlvWithinInterpolationError) {
  const Mission poly = LoadMission(kMissionPath);
  const Mission tab = LoadMission(kTablesPath);
  ASSERT_NE(tab.model.vehicle.aero.tables(), nullptr);
  const models::EntryModel a(poly.model), b(tab.model);
  const models::Scaling& s = a.scaling();
  double worst_lift = 0.0, worst_drag = 0.0;
  for (double v = 300.0; v < 7600.0; v += 7.3) {
    const models::AeroCoefficients p = poly.model.vehicle.aero.Evaluate(v);
    const models::AeroCoefficients t = tab.model.vehicle.aero.Evaluate(v, {300.0, 0.0});
    worst_lift = std::max(worst_lift, std::abs(t.lift / p.lift - 1.0));
    worst_drag = std::max(worst_drag, std::abs(t.drag / p.drag - 1.0));
    // The models' aerodynamic accelerations differ by the coefficients'
    // interpolation error only (the table model reads Mach from US76).
    const double r = s.RadiusFromAltitude(60e3), vs = s.SpeedToScaled(v);
    const models::AeroAccelerations fa = a.Aero(r, vs), fb = b.Aero(r, vs);
    EXPECT_NEAR(fb.lift_g / fa.lift_g, 1.0, 1e-4) << v;
    EXPECT_NEAR(fb.drag_g / fa.drag_g, 1.0, 1e-4) << v;
  }
  // Linear interpolation of alpha on 25 m/s knots and of CL, CD on 0.25 deg
  // knots: f'' h^2 / 8 is about 3e-4 deg in alpha and below 1e-5 in CL.
  EXPECT_LT(worst_lift, 1e-4);
  EXPECT_LT(worst_drag, 1e-4);
  RecordProperty("worst_lift_relative_error", std::to_string(worst_lift));
}

TEST(Mission, BadAeroTablesNameFileLineAndColumn) {
  WriteTemp("alpha.csv", "speed_m_s, alpha_deg\n0, 10\n5000, 20\n9000, 20\n");
  WriteTemp("cl.csv", "mach\\alpha_deg, 0, 30\n0, 0.0, 1.0\n50, 0.0, 1.0\n");
  WriteTemp("cd.csv", "mach\\alpha_deg, 0, 30\n0, 0.1, 0.9\n50, x, 0.9\n");
  WriteTemp("cd-ok.csv", "mach\\alpha_deg, 0, 30\n0, 0.1, 0.9\n50, 0.1, 0.9\n");
  WriteTemp("alpha-wide.csv", "speed_m_s, alpha_deg\n0, 10\n9000, 40\n");
  const std::size_t begin = ReadShipped().find("vehicle:");
  const std::size_t end = ReadShipped().find("atmosphere:");
  const auto with_vehicle = [&](const std::string& v) {
    std::string t = ReadShipped();
    return t.replace(begin, end - begin, v + "\n");
  };
  const auto tables = [](const std::string& alpha, const std::string& cd) {
    return "vehicle:\n  mass_kg: 1000.0\n  reference_area_m2: 1.0\n  angle_of_attack: {table: " +
           alpha + "}\n  lift_coefficient: {table: cl.csv}\n  drag_coefficient: {table: " + cd +
           "}\n";
  };
  EXPECT_EQ(LoadError(with_vehicle(tables("alpha.csv", "cd-ok.csv"))), "");
  const std::string cell = LoadError(with_vehicle(tables("alpha.csv", "cd.csv")));
  EXPECT_NE(cell.find("cd.csv:3: field 'column 2"), std::string::npos) << cell;
  const std::string missing = LoadError(with_vehicle(tables("nope.csv", "cd-ok.csv")));
  EXPECT_NE(missing.find("nope.csv"), std::string::npos) << missing;
  const std::string range = LoadError(with_vehicle(tables("alpha-wide.csv", "cd-ok.csv")));
  EXPECT_NE(range.find("alpha-wide.csv"), std::string::npos) << range;
  EXPECT_NE(range.find("outside the aero tables' angle-of-attack range [0, 30]"), std::string::npos)
      << range;
}

TEST(Mission, HeatRateForms) {
  const std::string shipped = ReadShipped();
  const std::string kq = "heat_rate_coefficient: 1.65e-4";
  const std::size_t at = shipped.find(kq);
  ASSERT_NE(at, std::string::npos);
  const auto with = [&](const std::string& block) {
    std::string t = shipped;
    return t.replace(at, shipped.find('\n', at) - at, block);
  };
  const Mission power =
      ParseMission(ConfigNode::LoadString(with("heat_rate: {model: power-law, coefficient: 2e-4, "
                                               "density_exponent: 0.6, speed_exponent: 3.0}"),
                                          "m.yaml"),
                   "");
  EXPECT_DOUBLE_EQ(power.model.heat_rate_coefficient, 2e-4);
  EXPECT_DOUBLE_EQ(power.model.heat_rate_density_exponent, 0.6);
  EXPECT_DOUBLE_EQ(power.model.heat_rate_speed_exponent, 3.0);
  ASSERT_TRUE(FindQuantity(power, "heat_rate.coefficient"));
  EXPECT_FALSE(FindQuantity(power, "heat_rate_coefficient"));
  // Sutton-Graves: kQ = k / sqrt(rn), n = 0.5, m = 3.
  std::string sg = with("heat_rate: {model: sutton-graves, planet_constant: 1.7415e-4}");
  sg = Replace(sg, "  mass_kg: 104305.0", "  mass_kg: 104305.0\n  nose_radius_m: 0.25");
  Mission m = ParseMission(ConfigNode::LoadString(sg, "m.yaml"), sg);
  EXPECT_NEAR(m.model.heat_rate_coefficient, 1.7415e-4 / 0.5, 1e-15);
  EXPECT_DOUBLE_EQ(m.model.heat_rate_speed_exponent, 3.0);
  SetQuantity(m, "vehicle.nose_radius_m", 1.0);
  EXPECT_NEAR(m.model.heat_rate_coefficient, 1.7415e-4, 1e-15);
  // Sutton-Graves needs the nose radius; both forms at once are rejected.
  EXPECT_NE(ErrorOf(with("heat_rate: {model: sutton-graves, planet_constant: 1.7e-4}"))
                .find("nose_radius_m"),
            std::string::npos);
  EXPECT_NE(
      ErrorOf(with(kq + "\nheat_rate: {model: power-law, coefficient: 1e-4}")).find("not both"),
      std::string::npos);
}

TEST(Mission, AtmosphereTableAndExponentialTemperature) {
  WriteTemp("atm.csv",
            "altitude_m, density_kg_m3, temperature_K\n0, 1.2, 288\n50000, 1e-3, 270\n"
            "150000, 1e-9, 500\n");
  const std::string table = Replace(ReadShipped(), "model: us76", "model: table\n  table: atm.csv");
  EXPECT_EQ(LoadError(table), "");
  const Mission m = LoadMission(::testing::TempDir() + "/mission.yaml");
  EXPECT_NEAR(m.model.atmosphere->Density(50000.0), 1e-3, 1e-15);
  EXPECT_NEAR(m.model.atmosphere->SpeedOfSound(50000.0).speed_m_s, std::sqrt(1.4 * 287.053 * 270.0),
              1e-9);
  // Exponential without a temperature: isothermal with the scale height's temperature g hs / R.
  const std::string expo =
      Replace(ReadShipped(), "model: us76",
              "model: exponential\n  density0_kg_m3: 1.2\n  scale_height_m: 7000.0");
  const Mission e = ParseMission(ConfigNode::LoadString(expo, "m.yaml"), expo);
  EXPECT_NEAR(e.model.atmosphere->SpeedOfSound(0.0).speed_m_s,
              std::sqrt(1.4 * 287.053 * 9.81 * 7000.0 / 287.053), 1e-9);
}

// The data files a mission names are recorded by the names it gives them,
// and a mission rebuilt from those copies alone (a store's /mission_files)
// reads only the copies: the same model without the files, a changed copy
// changes the model, a missing copy names the field.
TEST(Mission, DataFilesAreRecordedAndAMissionRebuildsFromTheCopies) {
  const Mission disk = LoadMission(kTablesPath);
  ASSERT_EQ(disk.data_files.size(), 3u);
  const std::string dir = std::string(CORRIDOR_SOURCE_DIR) + "/configs/missions/";
  for (const char* name :
       {"../vehicles/rlv/alpha.csv", "../vehicles/rlv/cl.csv", "../vehicles/rlv/cd.csv"}) {
    ASSERT_EQ(disk.data_files.count(name), 1u) << name;
    std::ifstream in(dir + name);
    EXPECT_EQ(disk.data_files.at(name), std::string(std::istreambuf_iterator<char>(in), {}));
  }
  // Parsed from somewhere else (a store), the relative names resolve nowhere:
  // without copies the files are looked for beside "store.h5:mission_yaml".
  const ConfigNode root = ConfigNode::LoadString(disk.text, "/nonexistent/store.h5:mission_yaml");
  EXPECT_THROW(ParseMission(root, disk.text), InputError);
  const Mission copy = ParseMission(root, disk.text, &disk.data_files);
  EXPECT_EQ(copy.data_files, disk.data_files);
  for (double v = 400.0; v < 7500.0; v += 97.0) {
    const models::AeroCoefficients a = disk.model.vehicle.aero.Evaluate(v, {300.0, 0.0});
    const models::AeroCoefficients b = copy.model.vehicle.aero.Evaluate(v, {300.0, 0.0});
    EXPECT_EQ(a.lift, b.lift) << v;
    EXPECT_EQ(a.drag, b.drag) << v;
  }
  // The copies, not the disk: doubling every CL of the copy doubles CL.
  std::map<std::string, std::string> changed = disk.data_files;
  const std::string cl = changed.at("../vehicles/rlv/cl.csv");
  const models::CsvTable t = models::ParseCsvTable(cl, "cl.csv");
  std::string doubled = t.header[0];
  for (std::size_t j = 1; j < t.header.size(); ++j) doubled += "," + t.header[j];
  doubled += "\n";
  for (const std::vector<double>& row : t.rows) {
    doubled += fmt::format("{:.17g}", row[0]);
    for (std::size_t j = 1; j < row.size(); ++j) doubled += fmt::format(",{:.17g}", 2.0 * row[j]);
    doubled += "\n";
  }
  changed["../vehicles/rlv/cl.csv"] = doubled;
  const Mission twice = ParseMission(root, disk.text, &changed);
  EXPECT_NEAR(twice.model.vehicle.aero.Evaluate(3000.0, {300.0, 0.0}).lift,
              2.0 * disk.model.vehicle.aero.Evaluate(3000.0, {300.0, 0.0}).lift, 1e-12);
  changed.erase("../vehicles/rlv/cd.csv");
  try {
    ParseMission(root, disk.text, &changed);
    ADD_FAILURE() << "a missing copy was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("drag_coefficient.table"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("../vehicles/rlv/cd.csv"), std::string::npos) << e.what();
  }
  // A mission without data files records none.
  EXPECT_TRUE(LoadMission(kMissionPath).data_files.empty());
}

TEST(Mission, DispersibleQuantities) {
  Mission m = LoadMission(kTablesPath);
  const std::optional<QuantityInfo> mass = FindQuantity(m, "vehicle.mass_kg");
  ASSERT_TRUE(mass);
  EXPECT_DOUBLE_EQ(mass->nominal, 104305.0);
  EXPECT_TRUE(mass->positive);
  ASSERT_TRUE(FindQuantity(m, "vehicle.lift_coefficient.scale"));
  EXPECT_FALSE(FindQuantity(LoadMission(kMissionPath), "vehicle.lift_coefficient.scale"));
  EXPECT_FALSE(FindQuantity(m, "vehicle.mass"));
  // Mass +10 %, area +5 %, CL scale 0.9, heat-rate coefficient +20 %, entry
  // speed +15 m/s, actuator 0.6 s: the multipliers that fly it.
  Mission truth = m;
  SetQuantity(truth, "vehicle.mass_kg", 1.1 * 104305.0);
  SetQuantity(truth, "vehicle.reference_area_m2", 1.05 * 391.22);
  SetQuantity(truth, "vehicle.lift_coefficient.scale", 0.9);
  SetQuantity(truth, "heat_rate_coefficient", 1.2 * 1.65e-4);
  SetQuantity(truth, "entry.speed_m_s", 7465.0);
  SetQuantity(truth, "plant.actuator_time_constant_s", 0.6);
  const TrueVehicle t = CompareToNominal(m, truth);
  EXPECT_NEAR(t.lift_multiplier, 1.05 / 1.1 * 0.9, 1e-14);
  EXPECT_NEAR(t.drag_multiplier, 1.05 / 1.1, 1e-14);
  EXPECT_NEAR(t.heat_rate_multiplier, 1.2, 1e-14);
  EXPECT_NEAR(t.actuator_time_constant_multiplier, 1.2, 1e-14);
  EXPECT_DOUBLE_EQ(t.entry.speed_m_s, 7465.0);
  // The multipliers reproduce the true vehicle's lift and drag accelerations.
  const models::EntryModel nominal(m.model), flown(truth.model);
  models::EnvironmentDispersion env;
  env.lift_multiplier = t.lift_multiplier;
  env.drag_multiplier = t.drag_multiplier;
  const models::AeroAccelerations an = nominal.Aero(1.01, 0.7, env), at = flown.Aero(1.01, 0.7);
  EXPECT_NEAR(an.lift_g / at.lift_g, 1.0, 1e-13);
  EXPECT_NEAR(an.drag_g / at.drag_g, 1.0, 1e-13);
  EXPECT_THROW(SetQuantity(truth, "planet.radius_m", 1.0), ApiError);
}

TEST(Mission, WhyNotDispersibleSaysWhat) {
  const Mission m = LoadMission(kMissionPath);
  const std::string none = WhyNotDispersible(m, "vehicle.mas_kg");
  EXPECT_NE(none.find("no numeric quantity 'vehicle.mas_kg'"), std::string::npos) << none;
  EXPECT_NE(none.find("vehicle.mass_kg"), std::string::npos) << none;  // the list
  EXPECT_NE(WhyNotDispersible(m, "planet.radius_m").find("cannot be dispersed"), std::string::npos);
  EXPECT_NE(WhyNotDispersible(m, "atmosphere.model").find("not a number"), std::string::npos);
}

// Free final time and terminal events (issue 18).

const std::string kFreeMissionPath =
    std::string(CORRIDOR_SOURCE_DIR) + "/configs/missions/rlv-entry-free-tf.yaml";

TEST(MissionFreeFinalTime, FixedMissionHasNoTerminalEvent) {
  const Mission m = LoadMission(kMissionPath);
  EXPECT_FALSE(m.free_final_time());
  EXPECT_FALSE(m.terminal.has_value());
  EXPECT_FALSE(m.plant.terminal.active());
  EXPECT_DOUBLE_EQ(m.PlantEndTime_s(), 1600.0);
}

TEST(MissionFreeFinalTime, ShippedFreeMissionParses) {
  const Mission m = LoadMission(kFreeMissionPath);
  ASSERT_TRUE(m.free_final_time());
  EXPECT_DOUBLE_EQ(m.flight_time_bounds->min_s, 1200.0);
  EXPECT_DOUBLE_EQ(m.flight_time_bounds->max_s, 2000.0);
  EXPECT_DOUBLE_EQ(m.flight_time_bounds->guess_s, 1600.0);
  EXPECT_DOUBLE_EQ(m.flight_time_s, 1600.0);
  ASSERT_TRUE(m.terminal.has_value());
  EXPECT_EQ(m.terminal->condition.quantity, plant::TerminalQuantity::kAltitude);
  EXPECT_DOUBLE_EQ(m.terminal->condition.level, 25000.0);
  EXPECT_DOUBLE_EQ(m.terminal->max_time_s, 2500.0);
  EXPECT_EQ(m.plant.terminal.quantity, plant::TerminalQuantity::kAltitude);
  EXPECT_DOUBLE_EQ(m.PlantEndTime_s(), 2500.0);
}

TEST(MissionFreeFinalTime, GuessDefaultsToTheMidpointAndConditionsParse) {
  const std::string fixed = ReadShipped();
  auto parse = [](const std::string& text) {
    return ParseMission(ConfigNode::LoadString(text, "t.yaml"), text);
  };
  const Mission mid =
      parse(Replace(fixed, "flight_time_s: 1600.0",
                    "flight_time_s: {min: 1000, max: 1800}\n"
                    "terminal: {condition: speed, speed_m_s: 800, max_time_s: 3000}"));
  EXPECT_DOUBLE_EQ(mid.flight_time_s, 1400.0);
  EXPECT_EQ(mid.plant.terminal.quantity, plant::TerminalQuantity::kSpeed);
  EXPECT_DOUBLE_EQ(mid.plant.terminal.level, 800.0);
  // A fixed flight time may end at an event too (the plant stops there).
  const Mission fixed_event =
      parse(Replace(fixed, "flight_time_s: 1600.0",
                    "flight_time_s: 1600.0\nterminal: {condition: energy, energy_J_kg: 5.0e5, "
                    "max_time_s: 2000}"));
  EXPECT_FALSE(fixed_event.free_final_time());
  EXPECT_EQ(fixed_event.plant.terminal.quantity, plant::TerminalQuantity::kEnergy);
  EXPECT_DOUBLE_EQ(fixed_event.PlantEndTime_s(), 2000.0);
}

TEST(MissionFreeFinalTime, BadFreeTimeInputIsRejectedByField) {
  const std::string fixed = ReadShipped();
  const std::string terminal =
      "\nterminal: {condition: altitude, altitude_m: 25000, max_time_s: 2500}";
  auto with = [&](const std::string& ft, const std::string& term) {
    return ErrorOf(Replace(fixed, "flight_time_s: 1600.0", ft + term));
  };
  EXPECT_NE(with("flight_time_s: {min: 1200, max: 2000}", "").find("terminal"), std::string::npos);
  EXPECT_NE(with("flight_time_s: {min: 1200, max: 1000}", terminal).find("flight_time_s.max"),
            std::string::npos);
  EXPECT_NE(with("flight_time_s: {min: 1200, max: 2000, guess: 2100}", terminal)
                .find("flight_time_s.guess"),
            std::string::npos);
  EXPECT_NE(with("flight_time_s: {min: 1200, max: 2000, typo: 1}", terminal).find("typo"),
            std::string::npos);
  EXPECT_NE(with("flight_time_s: {min: 1200, max: 2000}",
                 "\nterminal: {condition: mach, altitude_m: 25000, max_time_s: 2500}")
                .find("terminal.condition"),
            std::string::npos);
  // The level key must match the condition.
  EXPECT_NE(with("flight_time_s: {min: 1200, max: 2000}",
                 "\nterminal: {condition: speed, altitude_m: 25000, max_time_s: 2500}")
                .find("terminal.speed_m_s"),
            std::string::npos);
  EXPECT_NE(with("flight_time_s: {min: 1200, max: 2000}",
                 "\nterminal: {condition: altitude, altitude_m: 25000, speed_m_s: 9, "
                 "max_time_s: 2500}")
                .find("speed_m_s"),
            std::string::npos);
  // The safeguard must not cut the flight before its latest allowed time.
  EXPECT_NE(with("flight_time_s: {min: 1200, max: 2000}",
                 "\nterminal: {condition: altitude, altitude_m: 25000, max_time_s: 1900}")
                .find("terminal.max_time_s"),
            std::string::npos);
  EXPECT_NE(with("flight_time_s: {min: 1200, max: 2000}",
                 "\nterminal: {condition: altitude, altitude_m: 25000}")
                .find("max_time_s"),
            std::string::npos);
}

}  // namespace
}  // namespace corridor::mission
