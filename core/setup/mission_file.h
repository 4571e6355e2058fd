#pragma once
// A mission file as its users read it: the physical mission (core/mission)
// together with the typed settings of the file's component blocks, each
// parsed once, strictly, when the file is read: the trajectory optimizer's
// `optimizer:` block and, for the guidance law a caller names, the
// `guidance:` block. core/mission cannot hold these settings (core/scp and
// core/guidance depend on it), so this type lives one layer above both.
// `corridor optimize` and `simulate`, campaigns (montecarlo/campaign.cc, and
// through them `run`, `rerun` and the MPI runner) and the benchmarks read
// mission files through it. Schema: docs/file-formats.md ("Mission files").

#include <map>
#include <optional>
#include <string>

#include "core/common/config_node.h"
#include "core/guidance/registry.h"
#include "core/mission/mission.h"
#include "core/scp/scp.h"

namespace corridor::setup {

struct MissionFile {
  mission::Mission mission;
  // The `optimizer:` block as scp::ParseScpSettings reads it; the defaults
  // when the file has no such block.
  scp::ScpSettings optimizer;
  // The `guidance:` block parsed by the registered law named when the file
  // was read (MissionFileOptions::guidance_mode), with relative paths in it
  // resolved against the mission file's folder; unset when no law was named.
  // The block is optional: without one the law's defaults apply. Open-loop
  // guidance takes only the block's `objective` (the reference it flies)
  // and ignores its other keys, which belong to the closed-loop laws.
  std::optional<guidance::GuidanceSpec> guidance;
};

struct MissionFileOptions {
  // A registered law (guidance::LawNames()) to parse the `guidance:` block
  // for; empty: the block is not parsed (a campaign brings its own).
  std::string guidance_mode;
  // The folder relative paths in the `guidance:` block are resolved against
  // when the mission is parsed from text (LoadMissionFile uses the file's).
  std::string base_dir = ".";
  // As mission::ParseMission's stored_files: the copies of the data files
  // the mission names, read instead of the files on disk.
  const std::map<std::string, std::string>* stored_files = nullptr;
};

// Reads a mission file and parses its blocks. Throws InputError naming the
// file, the line and the field, as mission::LoadMission,
// scp::ParseScpSettings and the law's guidance parser do.
MissionFile LoadMissionFile(const std::string& path, const MissionFileOptions& options = {});
// The same from a mission's text (`root` is its YAML), for a mission stored
// with results.
MissionFile ParseMissionFile(const ConfigNode& root, const std::string& text,
                             const MissionFileOptions& options = {});

}  // namespace corridor::setup
