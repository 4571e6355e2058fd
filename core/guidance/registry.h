#pragma once
// The guidance laws by name: each registered law has a parser that turns its
// `guidance:` block into typed settings once (when the campaign or mission
// file is read, so bad settings are an InputError before anything flies) and
// a factory that builds the shared Guidance from those settings. `corridor
// simulate`, `run`, `rerun` and the MPI runner all build guidance through
// MakeGuidance. The list of laws is in registry.cc; docs/plugins.md shows how
// to add one.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/common/config_node.h"
#include "core/common/error.h"
#include "core/guidance/guidance.h"
#include "core/mission/mission.h"
#include "core/scp/scp.h"

namespace corridor::guidance {

// A law's typed settings (each law derives its own).
class LawSettings {
 public:
  virtual ~LawSettings() = default;
};

// What a law's parser may read besides its block: the mission it will fly,
// the typed settings of that mission file's `optimizer:` block (parsed once
// with the file, setup::MissionFile; the defaults when it has none), which
// the laws that optimize a reference start from, and the directory that
// relative paths in the block are resolved against (that of the file naming
// them).
struct GuidanceContext {
  const mission::Mission& mission;
  const scp::ScpSettings& optimizer;
  std::string base_dir = ".";
};

// A parsed `guidance:` block: the law's name and its typed settings.
struct GuidanceSpec {
  std::string mode;
  std::shared_ptr<const LawSettings> settings;
};

struct LawRegistration {
  std::string mode;  // the `guidance.mode` value
  // Parses the block (its `mode` key included); throws InputError naming the
  // file, line and field.
  std::function<std::shared_ptr<const LawSettings>(const ConfigNode& block,
                                                   const GuidanceContext& context)>
      parse;
  // Builds the law from its own settings for `mission` (which must outlive
  // it). May take seconds (a reference optimization); throws
  // std::runtime_error when the law cannot be built, InputError for a bad
  // file it names (a plug-in library).
  std::function<std::unique_ptr<Guidance>(const LawSettings& settings,
                                          const mission::Mission& mission)>
      make;
};

// The registered laws, in registration order.
const std::vector<LawRegistration>& RegisteredLaws();
std::vector<std::string> LawNames();

// Parses a `guidance:` block whose `mode` names a registered law.
GuidanceSpec ParseGuidance(const ConfigNode& block, const GuidanceContext& context);
// The same with the mode given (corridor simulate --guidance); the block's
// own `mode` key, if any, is ignored.
GuidanceSpec ParseGuidance(const std::string& mode, const ConfigNode& block,
                           const GuidanceContext& context);

// Builds the law a spec names. Throws ApiError for a spec of no registered law.
std::unique_ptr<Guidance> MakeGuidance(const GuidanceSpec& spec, const mission::Mission& mission);

// Casts a law's settings to its own type (ApiError if they are another law's).
template <typename T>
const T& SettingsAs(const LawSettings& settings) {
  const T* typed = dynamic_cast<const T*>(&settings);
  if (!typed) throw ApiError("guidance settings of another law");
  return *typed;
}

}  // namespace corridor::guidance
