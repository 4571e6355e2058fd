// Tests of core/io/mission_files.cc: the /mission_files group round trips
// names as a mission writes them (with '/' and '..') and texts of any size,
// and a file without the group has no copies.
#include "core/io/mission_files.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

namespace corridor::io {
namespace {

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("corridor_mission_files_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

TEST(MissionFiles, RoundTripNamesAndTexts) {
  const std::string path = TempPath("round.h5");
  std::string big;
  for (int i = 0; i < 20000; ++i) big += std::to_string(i) + ", 0.5, 1e-3\n";  // ~300 kB
  const std::map<std::string, std::string> files = {
      {"../vehicles/rlv/cl.csv", "mach\\alpha_deg, 0, 30\n0, 0.1, 0.9\n"},
      {"/abs/path/atm.csv", big},
      {"alpha.csv", ""},
  };
  {
    h5::File file = h5::File::Create(path);
    WriteMissionFiles(file, files);
  }
  const h5::File file = h5::File::Open(path, h5::OpenMode::kReadOnly);
  EXPECT_EQ(ReadMissionFiles(file), files);
  std::filesystem::remove(path);
}

TEST(MissionFiles, NoGroupAndAnEmptyGroupHaveNoCopies) {
  const std::string none = TempPath("none.h5"), empty = TempPath("empty.h5");
  {
    h5::File a = h5::File::Create(none);
    a.SetAttribute("mission_yaml", "name: x");
    h5::File b = h5::File::Create(empty);
    WriteMissionFiles(b, {});
  }
  EXPECT_TRUE(ReadMissionFiles(h5::File::Open(none, h5::OpenMode::kReadOnly)).empty());
  const h5::File b = h5::File::Open(empty, h5::OpenMode::kReadOnly);
  EXPECT_TRUE(b.IsGroup("mission_files"));
  EXPECT_TRUE(ReadMissionFiles(b).empty());
  std::filesystem::remove(none);
  std::filesystem::remove(empty);
}

}  // namespace
}  // namespace corridor::io
