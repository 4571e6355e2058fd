#include "core/guidance/registry.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

namespace corridor::guidance {

// The registrations, each defined beside its law. A new law adds its
// declaration and its entry here.
LawRegistration OpenLoopLaw();  // open_loop.cc
LawRegistration OfflineLaw();   // closed_loop.cc
LawRegistration OnlineLaw();    // closed_loop.cc
LawRegistration PluginLaw();    // plugin_law.cc

const std::vector<LawRegistration>& RegisteredLaws() {
  static const std::vector<LawRegistration> laws = {
      OpenLoopLaw(),
      OfflineLaw(),
      OnlineLaw(),
      PluginLaw(),
  };
  return laws;
}

std::vector<std::string> LawNames() {
  std::vector<std::string> names;
  for (const LawRegistration& law : RegisteredLaws()) names.push_back(law.mode);
  return names;
}

namespace {

const LawRegistration* Find(const std::string& mode) {
  for (const LawRegistration& law : RegisteredLaws()) {
    if (law.mode == mode) return &law;
  }
  return nullptr;
}

}  // namespace

GuidanceSpec ParseGuidance(const ConfigNode& block, const GuidanceContext& context) {
  block.ExpectMap();
  return ParseGuidance(block.GetEnum("mode", LawNames()), block, context);
}

GuidanceSpec ParseGuidance(const std::string& mode, const ConfigNode& block,
                           const GuidanceContext& context) {
  const LawRegistration* law = Find(mode);
  if (!law) {
    block.FailAt("mode", fmt::format("one of {}, not '{}'", fmt::join(LawNames(), ", "), mode));
  }
  block.ExpectMap();
  return {mode, law->parse(block, context)};
}

std::unique_ptr<Guidance> MakeGuidance(const GuidanceSpec& spec, const mission::Mission& mission) {
  const LawRegistration* law = Find(spec.mode);
  if (!law || !spec.settings) throw ApiError("MakeGuidance: no registered law '" + spec.mode + "'");
  return law->make(*spec.settings, mission);
}

}  // namespace corridor::guidance
