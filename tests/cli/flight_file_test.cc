// Tests of cli/flight_file.cc: the HDF5 file of `simulate --out` and
// `optimize --out`, checked by a round trip. A trajectory whose every sample
// is chosen here and the table-vehicle mission (which names data files) are
// written, then read back through the readers of core/io and core/h5: the
// trajectory, the mission text, its data files and the root attributes must
// come back as written.
#include <gtest/gtest.h>

#include <cstddef>
#include <map>
#include <regex>
#include <string>

#include "cli/output.h"
#include "core/h5/h5.h"
#include "core/io/mission_files.h"
#include "core/io/trajectory_io.h"
#include "core/mission/mission.h"
#include "corridor/version.h"
#include "tests/cli/cli_test_util.h"

namespace corridor::cli {
namespace {

// Five samples; column c holds 1000 c + sample index + 0.25.
plant::Trajectory MadeUpTrajectory() {
  plant::Trajectory t;
  std::size_t c = 0;
  for (std::vector<double>* column : t.ColumnData()) {
    for (int i = 0; i < 5; ++i) column->push_back(1000.0 * static_cast<double>(c) + i + 0.25);
    ++c;
  }
  return t;
}

TEST(FlightFile, ARoundTripReturnsWhatWasWritten) {
  const mission::Mission m = mission::LoadMission(std::string(CORRIDOR_SOURCE_DIR) +
                                                  "/configs/missions/rlv-entry-tables.yaml");
  ASSERT_FALSE(m.data_files.empty());
  const plant::Trajectory written = MadeUpTrajectory();
  test::ScratchDir dir;
  const std::string path = dir.File("flight.h5");
  WriteFlightFile(path, m, "open-loop", written);

  const h5::File file = h5::File::Open(path);
  EXPECT_EQ(file.GetAttribute<std::string>("corridor_version"), kVersion);
  EXPECT_EQ(file.GetAttribute<std::string>("guidance"), "open-loop");
  EXPECT_EQ(file.GetAttribute<std::string>("mission_yaml"), m.text);
  EXPECT_TRUE(std::regex_match(file.GetAttribute<std::string>("created_utc"),
                               std::regex(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ)")));
  EXPECT_EQ(io::ReadMissionFiles(file), m.data_files);

  const plant::Trajectory read = io::ReadTrajectory(file, "/trajectory");
  ASSERT_EQ(read.size(), 5u);
  const std::vector<plant::Trajectory::Column> a = written.Columns(), b = read.Columns();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t c = 0; c < a.size(); ++c) {
    EXPECT_STREQ(a[c].name, b[c].name);
    EXPECT_EQ(*a[c].values, *b[c].values) << a[c].name;
  }
  // The trajectory group's datasets carry their units.
  EXPECT_EQ(
      file.OpenGroup("/trajectory").OpenDataset("altitude_m").GetAttribute<std::string>("units"),
      "m");
}

}  // namespace
}  // namespace corridor::cli
