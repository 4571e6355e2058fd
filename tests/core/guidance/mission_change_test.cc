// The in-flight target changes: the four named cases against Table 6.2 of
// the dissertation (docs: /work/shared/reference/rlv-entry-benchmark.md), and
// the mission_change block of a campaign or a --mission-change file.
#include "core/guidance/mission_change.h"

#include <gtest/gtest.h>

#include <string>

#include "core/common/config_node.h"
#include "core/common/error.h"

namespace corridor::guidance {
namespace {

mission::Target Base() {
  mission::Target t;
  t.altitude_m = 25000.0;
  t.longitude_deg = 12.0;
  t.latitude_deg = 70.0;
  t.flight_path_deg = -5.0;
  t.heading_deg = 90.0;
  return t;
}

// Table 6.2: (t, h_f, theta_f, phi_f), an empty cell keeping the base value.
TEST(NamedMissionChange, TheFourCasesOfTable62) {
  const mission::Target b = Base();
  struct Row {
    const char* name;
    double time_s, altitude_m, longitude_deg, latitude_deg;
  };
  const Row rows[] = {{"case1", 480.0, b.altitude_m, 14.0, 69.0},
                      {"case2", 480.0, 24000.0, 10.0, b.latitude_deg},
                      {"case3", 720.0, 24000.0, b.longitude_deg, 69.0},
                      {"case4", 720.0, b.altitude_m, 10.0, 71.0}};
  for (const Row& r : rows) {
    SCOPED_TRACE(r.name);
    const std::optional<MissionChange> c = NamedMissionChange(r.name, b);
    ASSERT_TRUE(c);
    EXPECT_EQ(c->name, r.name);
    EXPECT_EQ(c->time_s, r.time_s);
    EXPECT_EQ(c->target.altitude_m, r.altitude_m);
    EXPECT_EQ(c->target.longitude_deg, r.longitude_deg);
    EXPECT_EQ(c->target.latitude_deg, r.latitude_deg);
    // The flight-path angle and heading are never changed.
    EXPECT_EQ(c->target.flight_path_deg, b.flight_path_deg);
    EXPECT_EQ(c->target.heading_deg, b.heading_deg);
  }
  EXPECT_FALSE(NamedMissionChange("case5", b));
  EXPECT_FALSE(NamedMissionChange("Case1", b));
}

mission::Mission SmallMission() {
  mission::Mission m;
  m.flight_time_s = 1000.0;
  m.entry.altitude_m = 100e3;
  m.target = Base();
  return m;
}

TEST(ParseMissionChange, ReadsTheBlockOverTheMissionsTarget) {
  const ConfigNode root = ConfigNode::LoadString(
      "mission_change:\n  name: north\n  time_s: 600\n  target: {latitude_deg: 72.5}\n", "c.yaml");
  const MissionChange c = ParseMissionChange(root.Child("mission_change"), SmallMission());
  EXPECT_EQ(c.name, "north");
  EXPECT_EQ(c.time_s, 600.0);
  EXPECT_EQ(c.target.latitude_deg, 72.5);
  EXPECT_EQ(c.target.longitude_deg, Base().longitude_deg);
  EXPECT_EQ(c.target.altitude_m, Base().altitude_m);
}

TEST(ParseMissionChange, RejectsUnknownKeysAndOutOfRangeValues) {
  const mission::Mission m = SmallMission();
  auto parse = [&](const std::string& text) {
    const ConfigNode root = ConfigNode::LoadString(text, "c.yaml");
    return ParseMissionChange(root.Child("mission_change"), m);
  };
  // After the end of the flight.
  EXPECT_THROW(parse("mission_change:\n  time_s: 1001\n  target: {}\n"), InputError);
  // Above the entry altitude.
  EXPECT_THROW(parse("mission_change:\n  time_s: 10\n  target: {altitude_m: 100001}\n"),
               InputError);
  EXPECT_THROW(parse("mission_change:\n  time_s: 10\n  target: {speed_m_s: 900}\n"), InputError);
  EXPECT_THROW(parse("mission_change:\n  time_s: 10\n  when: now\n  target: {}\n"), InputError);
}

}  // namespace
}  // namespace corridor::guidance
