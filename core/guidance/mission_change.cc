#include "core/guidance/mission_change.h"

namespace corridor::guidance {

std::optional<MissionChange> NamedMissionChange(const std::string& name,
                                                const mission::Target& base) {
  MissionChange c;
  c.name = name;
  c.target = base;
  if (name == "case1") {
    c.time_s = 480.0;
    c.target.longitude_deg = 14.0;
    c.target.latitude_deg = 69.0;
  } else if (name == "case2") {
    c.time_s = 480.0;
    c.target.altitude_m = 24000.0;
    c.target.longitude_deg = 10.0;
  } else if (name == "case3") {
    c.time_s = 720.0;
    c.target.altitude_m = 24000.0;
    c.target.latitude_deg = 69.0;
  } else if (name == "case4") {
    c.time_s = 720.0;
    c.target.longitude_deg = 10.0;
    c.target.latitude_deg = 71.0;
  } else {
    return std::nullopt;
  }
  return c;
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
