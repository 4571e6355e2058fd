#include "core/guidance/mission_change.h"

namespace corridor::guidance {

namespace {

// The dissertation's four in-flight target changes (Table 6.2): when each
// happens and the target coordinates it moves (unset ones keep the base's).
struct NamedChange {
  const char* name;
  double time_s;
  std::optional<double> altitude_m, longitude_deg, latitude_deg;
};
const NamedChange kNamedChanges[] = {{"case1", 480.0, std::nullopt, 14.0, 69.0},
                                     {"case2", 480.0, 24000.0, 10.0, std::nullopt},
                                     {"case3", 720.0, 24000.0, std::nullopt, 69.0},
                                     {"case4", 720.0, std::nullopt, 10.0, 71.0}};

}  // namespace

std::optional<MissionChange> NamedMissionChange(const std::string& name,
                                                const mission::Target& base) {
  for (const NamedChange& n : kNamedChanges) {
    if (name != n.name) continue;
    MissionChange c;
    c.name = name;
    c.time_s = n.time_s;
    c.target = base;
    c.target.altitude_m = n.altitude_m.value_or(base.altitude_m);
    c.target.longitude_deg = n.longitude_deg.value_or(base.longitude_deg);
    c.target.latitude_deg = n.latitude_deg.value_or(base.latitude_deg);
    return c;
  }
  return std::nullopt;
}

MissionChange ParseMissionChange(const ConfigNode& node, const mission::Mission& m) {
  node.ExpectOnly({"name", "time_s", "target"});
  MissionChange c;
  c.name = node.GetString("name", "mission-change");
  c.time_s = node.GetDoubleIn("time_s", 0.0, m.flight_time_s);
  c.target = m.target;
  const ConfigNode t = node.Child("target");
  t.ExpectOnly({"altitude_m", "longitude_deg", "latitude_deg", "flight_path_deg", "heading_deg"});
  c.target.altitude_m = t.GetDoubleIn("altitude_m", 0.0, m.entry.altitude_m, c.target.altitude_m);
  c.target.longitude_deg = t.GetDoubleIn("longitude_deg", -360.0, 360.0, c.target.longitude_deg);
  c.target.latitude_deg = t.GetDoubleIn("latitude_deg", -89.0, 89.0, c.target.latitude_deg);
  c.target.flight_path_deg =
      t.GetDoubleIn("flight_path_deg", -89.0, 89.0, c.target.flight_path_deg);
  c.target.heading_deg = t.GetDoubleIn("heading_deg", -360.0, 360.0, c.target.heading_deg);
  return c;
}

MissionChange LoadMissionChange(const std::string& path, const mission::Mission& m) {
  const ConfigNode root = ConfigNode::LoadFile(path);
  root.ExpectOnly({"mission_change"});
  return ParseMissionChange(root.Child("mission_change"), m);
}

}  // namespace corridor::guidance
