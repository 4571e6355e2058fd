#include "core/setup/mission_file.h"

#include <filesystem>
#include <utility>

#include "core/common/files.h"

namespace corridor::setup {
namespace {

// The `guidance:` block as `mode` reads it. Open loop flies a constant bank
// (given on the command line) or the optimized reference, so it takes only
// the block's `objective`; the other laws parse the whole block.
guidance::GuidanceSpec ParseMissionGuidance(const ConfigNode& root, const MissionFile& file,
                                            const MissionFileOptions& options) {
  const std::optional<ConfigNode> block = root.OptionalChild("guidance");
  const guidance::GuidanceContext context{file.mission, file.optimizer, options.base_dir};
  if (options.guidance_mode == "open-loop") {
    YAML::Node open(YAML::NodeType::Map);
    open["mode"] = "open-loop";
    if (block && block->Has("objective")) open["objective"] = block->GetString("objective");
    return guidance::ParseGuidance("open-loop", ConfigNode(open, file.mission.source, "guidance"),
                                   context);
  }
  return guidance::ParseGuidance(
      options.guidance_mode,
      block ? *block : ConfigNode(YAML::Node(YAML::NodeType::Map), file.mission.source, "guidance"),
      context);
}

// What the free-final-time optimizer (core/scp/free_time.h) supports: the
// exact discretization, the basic algorithm and no step acceleration. A
// mission file asking otherwise is bad input, named at its key.
void CheckFreeFinalTimeOptimizer(const ConfigNode& root, const std::optional<ConfigNode>& block,
                                 const scp::ScpSettings& settings) {
  auto fail = [&](const std::string& key, const std::string& expected) {
    if (block) block->FailAt(key, expected);
    root.FailAt("optimizer", expected);
  };
  if (settings.discretization != scp::Discretization::kExact)
    fail("discretization", "exact: a free final time (flight_time_s: {min, max}) needs it");
  if (settings.algorithm != scp::Algorithm::kBasic)
    fail("algorithm", "basic: a free final time (flight_time_s: {min, max}) supports no other");
  if (settings.step_acceleration.value_or(false))
    fail("step_acceleration",
         "false: step acceleration is not implemented under a free final time");
}

}  // namespace

MissionFile ParseMissionFile(const ConfigNode& root, const std::string& text,
                             const MissionFileOptions& options) {
  MissionFile file;
  file.mission = mission::ParseMission(root, text, options.stored_files);
  const std::optional<ConfigNode> optimizer = root.OptionalChild("optimizer");
  if (optimizer) file.optimizer = scp::ParseScpSettings(*optimizer);
  if (file.mission.free_final_time()) CheckFreeFinalTimeOptimizer(root, optimizer, file.optimizer);
  if (!options.guidance_mode.empty()) file.guidance = ParseMissionGuidance(root, file, options);
  return file;
}

MissionFile LoadMissionFile(const std::string& path, const MissionFileOptions& options) {
  const std::string text = ReadInputFile(path, "a mission file");
  std::filesystem::path dir = std::filesystem::path(path).parent_path();
  if (dir.empty()) dir = ".";
  MissionFileOptions from_file = options;
  from_file.base_dir = dir.string();
  return ParseMissionFile(ConfigNode::LoadString(text, path), text, from_file);
}

}  // namespace corridor::setup
