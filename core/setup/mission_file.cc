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

}  // namespace

MissionFile ParseMissionFile(const ConfigNode& root, const std::string& text,
                             const MissionFileOptions& options) {
  MissionFile file;
  file.mission = mission::ParseMission(root, text, options.stored_files);
  if (const std::optional<ConfigNode> optimizer = root.OptionalChild("optimizer")) {
    file.optimizer = scp::ParseScpSettings(*optimizer);
  }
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
