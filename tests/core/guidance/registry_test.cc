// Tests of core/guidance/registry.cc: the registered laws by name, a block
// parsed by the law its `mode` names (or the mode given), unknown modes as
// input errors naming the field, and a spec built into the law it names.
#include "core/guidance/registry.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "core/common/error.h"
#include "core/guidance/closed_loop.h"
#include "core/guidance/open_loop.h"

namespace corridor::guidance {
namespace {

const std::string kMission = std::string(CORRIDOR_SOURCE_DIR) + "/configs/missions/rlv-entry.yaml";

TEST(Registry, TheBuiltInLawsAreRegisteredOnceInOrder) {
  const std::vector<std::string> names = LawNames();
  for (const std::string law : {"open-loop", "offline", "online", "plugin"}) {
    EXPECT_EQ(std::count(names.begin(), names.end(), law), 1) << law;
  }
  ASSERT_EQ(names.size(), RegisteredLaws().size());
  for (std::size_t i = 0; i < names.size(); ++i) EXPECT_EQ(names[i], RegisteredLaws()[i].mode);
}

TEST(Registry, ABlockIsParsedByTheLawItsModeNames) {
  const mission::Mission m = mission::LoadMission(kMission);
  const scp::ScpSettings optimizer;
  const ConfigNode block =
      ConfigNode::LoadString("guidance: {mode: open-loop, bank_deg: 35}\n", "c.yaml");
  const GuidanceSpec spec = ParseGuidance(block.Child("guidance"), {m, optimizer});
  EXPECT_EQ(spec.mode, "open-loop");
  const auto& settings = SettingsAs<OpenLoopSettings>(*spec.settings);
  ASSERT_TRUE(settings.bank_deg.has_value());
  EXPECT_DOUBLE_EQ(*settings.bank_deg, 35.0);
  // A law's settings are not another's.
  EXPECT_THROW(SettingsAs<ClosedLoopLawSettings>(*spec.settings), ApiError);
  const std::unique_ptr<Guidance> g = MakeGuidance(spec, m);
  EXPECT_EQ(g->Name(), "open-loop");
  // With the mode given, the block's own mode is ignored.
  const GuidanceSpec given =
      ParseGuidance("open-loop",
                    ConfigNode::LoadString("guidance: {mode: online, bank_deg: 20}\n", "c.yaml")
                        .Child("guidance"),
                    {m, optimizer});
  EXPECT_EQ(given.mode, "open-loop");
}

TEST(Registry, AnUnknownModeIsAnInputErrorNamingTheField) {
  const mission::Mission m = mission::LoadMission(kMission);
  const scp::ScpSettings optimizer;
  try {
    ParseGuidance(
        ConfigNode::LoadString("guidance: {mode: warp-drive}\n", "c.yaml").Child("guidance"),
        {m, optimizer});
    FAIL() << "warp-drive accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "guidance.mode") << e.what();
    EXPECT_EQ(e.source(), "c.yaml") << e.what();
    for (const std::string& law : LawNames())
      EXPECT_NE(std::string(e.what()).find(law), std::string::npos) << e.what();
  }
  GuidanceSpec unknown;
  unknown.mode = "warp-drive";
  EXPECT_THROW(MakeGuidance(unknown, m), ApiError);
}

}  // namespace
}  // namespace corridor::guidance
