// Tests of core/setup/mission_file.cc: the physical mission and the typed
// settings of the file's optimizer and guidance blocks, parsed once when
// the file is read, checked against the values the test files state.
#include "core/setup/mission_file.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/common/error.h"
#include "core/guidance/closed_loop.h"
#include "core/guidance/open_loop.h"

namespace corridor::setup {
namespace {

namespace fs = std::filesystem;

const std::string kMissionDir = std::string(CORRIDOR_SOURCE_DIR) + "/configs/missions";

// The shipped mission's text with its optimizer block replaced by `blocks`.
std::string MissionWith(const std::string& blocks) {
  std::ifstream in(kMissionDir + "/rlv-entry.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t at = text.find("\noptimizer:");
  EXPECT_NE(at, std::string::npos) << "the shipped mission's optimizer block moved";
  return text.substr(0, at + 1) + blocks;
}

std::string Write(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

// The message of the InputError `f` throws ("" when it throws none).
template <typename F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(MissionFile, ReadsTheMissionAndItsOptimizerBlock) {
  // rlv-entry-free-tf.yaml: `max_iterations: 100`, `discretization: exact`.
  const std::string path = kMissionDir + "/rlv-entry-free-tf.yaml";
  const MissionFile file = LoadMissionFile(path);
  const mission::Mission plain = mission::LoadMission(path);
  EXPECT_EQ(file.mission.name, plain.name);
  EXPECT_EQ(file.mission.text, plain.text);
  EXPECT_EQ(file.mission.entry.altitude_m, plain.entry.altitude_m);
  EXPECT_TRUE(file.mission.free_final_time());
  EXPECT_EQ(file.optimizer.max_iterations, 100);
  EXPECT_EQ(file.optimizer.intervals, 200);
  EXPECT_EQ(file.optimizer.discretization, scp::Discretization::kExact);
  EXPECT_EQ(file.optimizer.objective, scp::Objective::kMinFinalSpeed);
  EXPECT_FALSE(file.guidance.has_value());
}

TEST(MissionFile, WithoutAnOptimizerBlockTheDefaultsApply) {
  const MissionFile file = LoadMissionFile(Write("no-optimizer.yaml", MissionWith("")));
  const scp::ScpSettings defaults;
  EXPECT_EQ(file.optimizer.max_iterations, defaults.max_iterations);
  EXPECT_EQ(file.optimizer.intervals, defaults.intervals);
  EXPECT_EQ(file.optimizer.objective, defaults.objective);
}

TEST(MissionFile, ABadOptimizerBlockNamesTheFileLineAndField) {
  const std::string text = MissionWith("optimizer:\n  max_iterations: 7\n  nodes: 3\n");
  const std::string path = Write("bad-optimizer.yaml", text);
  const std::string before = text.substr(0, text.find("  nodes: 3"));
  const auto line = std::count(before.begin(), before.end(), '\n') + 1;
  const std::string what = ErrorOf([&] { LoadMissionFile(path); });
  EXPECT_NE(what.find(path + ":" + std::to_string(line)), std::string::npos) << what;
  EXPECT_NE(what.find("optimizer.nodes"), std::string::npos) << what;
  const std::string map = ErrorOf(
      [&] { LoadMissionFile(Write("scalar-optimizer.yaml", MissionWith("optimizer: 3\n"))); });
  EXPECT_NE(map.find("optimizer"), std::string::npos) << map;
}

// The guidance block is parsed by the law named when the file is read, over
// the file's optimizer settings; without a law it is not parsed (a
// campaign's own block applies).
TEST(MissionFile, TheGuidanceBlockIsParsedForTheNamedLaw) {
  const std::string path =
      Write("guided.yaml", MissionWith("optimizer:\n  max_iterations: 41\n"
                                       "guidance:\n  cycles: 7\n  terminal_weight: 123\n"
                                       "  objective: min-heat-load\n"));
  for (const std::string mode : {"offline", "online"}) {
    const MissionFile file = LoadMissionFile(path, {mode});
    ASSERT_TRUE(file.guidance.has_value());
    EXPECT_EQ(file.guidance->mode, mode);
    const guidance::ClosedLoopSettings& loop =
        guidance::SettingsAs<guidance::ClosedLoopLawSettings>(*file.guidance->settings).loop;
    EXPECT_EQ(loop.cycles, 7);
    EXPECT_EQ(loop.tracking.terminal_weight, 123.0);
    EXPECT_EQ(loop.reference.max_iterations, 41);
    EXPECT_EQ(loop.reference.objective, scp::Objective::kMinHeatLoad);
  }
  // Open loop takes the objective only and ignores the closed-loop keys.
  const MissionFile open = LoadMissionFile(path, {"open-loop"});
  ASSERT_TRUE(open.guidance.has_value());
  const auto& o = guidance::SettingsAs<guidance::OpenLoopSettings>(*open.guidance->settings);
  EXPECT_FALSE(o.bank_deg.has_value());
  EXPECT_EQ(o.reference.objective, scp::Objective::kMinHeatLoad);
  EXPECT_EQ(o.reference.max_iterations, 41);
  // Without a block, the law's defaults over the optimizer settings.
  const MissionFile bare = LoadMissionFile(
      Write("bare.yaml", MissionWith("optimizer:\n  max_iterations: 41\n")), {"offline"});
  const guidance::ClosedLoopSettings& loop =
      guidance::SettingsAs<guidance::ClosedLoopLawSettings>(*bare.guidance->settings).loop;
  EXPECT_EQ(loop.cycles, guidance::ClosedLoopSettings{}.cycles);
  EXPECT_EQ(loop.reference.max_iterations, 41);
}

TEST(MissionFile, ABadGuidanceBlockIsAnErrorOnlyForTheLawThatReadsIt) {
  const std::string path = Write("bad-guidance.yaml", MissionWith("guidance:\n  cycle: 7\n"));
  EXPECT_NO_THROW(LoadMissionFile(path));
  EXPECT_NO_THROW(LoadMissionFile(path, {"open-loop"}));
  const std::string what = ErrorOf([&] { LoadMissionFile(path, {"offline"}); });
  EXPECT_NE(what.find(path), std::string::npos) << what;
  EXPECT_NE(what.find("guidance.cycle"), std::string::npos) << what;
  // A plug-in library is resolved against the mission file's folder.
  const std::string plugin =
      Write("plugin.yaml", MissionWith("guidance:\n  mode: plugin\n  library: no-such-law.so\n"));
  const std::string missing = ErrorOf([&] { LoadMissionFile(plugin, {"plugin"}); });
  EXPECT_NE(missing.find((fs::path(plugin).parent_path() / "no-such-law.so").string()),
            std::string::npos)
      << missing;
  EXPECT_NE(missing.find("guidance.library"), std::string::npos) << missing;
}

// A free-final-time mission's optimizer block must ask for what the
// free-final-time optimizer supports (core/scp/free_time.h): the error names
// the key, on its line, when the file is read, so that `run` and `simulate`
// exit 2 as `optimize` does instead of failing when the reference is
// optimized.
TEST(MissionFile, AFreeFinalTimeMissionRefusesWhatItsOptimizerCannotDo) {
  std::ifstream in(kMissionDir + "/rlv-entry-free-tf.yaml");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string basic = "  algorithm: basic";
  ASSERT_NE(text.find(basic), std::string::npos);
  auto with = [&](const std::string& name, const std::string& line) {
    std::string t = text;
    t.replace(t.find(basic), basic.size(), line);
    return Write(name, t);
  };
  const std::string trust =
      ErrorOf([&] { LoadMissionFile(with("free-trust.yaml", "  algorithm: trust-region")); });
  EXPECT_NE(trust.find("optimizer.algorithm"), std::string::npos) << trust;
  EXPECT_NE(trust.find("basic"), std::string::npos) << trust;
  const std::string exact = "  discretization: exact";
  ASSERT_NE(text.find(exact), std::string::npos);
  std::string trapezoid_text = text;
  trapezoid_text.replace(trapezoid_text.find(exact), exact.size(), "  discretization: trapezoid");
  const std::string trapezoid =
      ErrorOf([&] { LoadMissionFile(Write("free-trapezoid.yaml", trapezoid_text)); });
  EXPECT_NE(trapezoid.find("optimizer.discretization"), std::string::npos) << trapezoid;
  const std::string accelerated = ErrorOf([&] {
    LoadMissionFile(with("free-accel.yaml", "  algorithm: basic\n  step_acceleration: true"));
  });
  EXPECT_NE(accelerated.find("optimizer.step_acceleration"), std::string::npos) << accelerated;
  EXPECT_NO_THROW(
      LoadMissionFile(with("free-ok.yaml", "  algorithm: basic\n  step_acceleration: false")));
}

// From text, as a store rebuilds it: the same settings as from the file.
TEST(MissionFile, ParsedFromTextAsFromTheFile) {
  const std::string path = kMissionDir + "/rlv-entry-free-tf.yaml";
  const MissionFile disk = LoadMissionFile(path);
  const MissionFile text =
      ParseMissionFile(ConfigNode::LoadString(disk.mission.text, "store:mission_yaml"),
                       disk.mission.text, {"", ".", &disk.mission.data_files});
  EXPECT_EQ(text.mission.text, disk.mission.text);
  EXPECT_EQ(text.optimizer.max_iterations, disk.optimizer.max_iterations);
  EXPECT_EQ(text.optimizer.discretization, disk.optimizer.discretization);
}

}  // namespace
}  // namespace corridor::setup
