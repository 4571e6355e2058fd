#include "core/guidance/open_loop.h"

#include <utility>

#include "core/guidance/closed_loop.h"
#include "core/scp/verification.h"

namespace corridor::guidance {

OpenLoopGuidance::OpenLoopGuidance(const mission::Mission& mission,
                                   std::shared_ptr<const models::EntryModel> model,
                                   plant::BankCommand command)
    : Guidance(mission, std::move(model)), command_(std::move(command)) {}

CycleSchedule OpenLoopGuidance::Schedule(const TrialSetup& /*setup*/) const {
  return {1, mission().PlantEndTime_s()};
}

namespace {

// Flies the fixed command whatever it is told; keeps no cycle records.
class OpenLoopTrial final : public TrialLaw {
 public:
  explicit OpenLoopTrial(const plant::BankCommand& command) : command_(command) {}
  CycleOutput Cycle(const CycleInput& /*input*/) override { return {command_, std::nullopt, {}}; }

 private:
  const plant::BankCommand& command_;
};

}  // namespace

std::unique_ptr<TrialLaw> OpenLoopGuidance::Start(const TrialSetup& /*setup*/) const {
  return std::make_unique<OpenLoopTrial>(command_);
}

LawRegistration OpenLoopLaw() {
  LawRegistration r;
  r.mode = "open-loop";
  r.parse = [](const ConfigNode& block, const GuidanceContext& context) {
    block.ExpectOnly({"mode", "bank_deg", "objective"});
    auto s = std::make_shared<OpenLoopSettings>();
    if (block.Has("bank_deg")) s->bank_deg = block.GetDoubleIn("bank_deg", -180.0, 180.0);
    s->reference = context.optimizer;
    if (block.Has("objective")) {
      s->reference.objective =
          scp::ParseObjective(block.GetString("objective"), block.source(), "guidance.objective");
    }
    return std::shared_ptr<const LawSettings>(std::move(s));
  };
  r.make = [](const LawSettings& settings,
              const mission::Mission& mission) -> std::unique_ptr<Guidance> {
    const auto& s = SettingsAs<OpenLoopSettings>(settings);
    auto model = std::make_shared<const models::EntryModel>(mission.model);
    if (s.bank_deg) {
      return std::make_unique<OpenLoopGuidance>(mission, std::move(model),
                                                plant::BankCommand::Constant(*s.bank_deg));
    }
    const scp::NodeTrajectory reference = OptimizeReference(mission, *model, s.reference);
    return std::make_unique<OpenLoopGuidance>(mission, std::move(model),
                                              scp::BankCommandOf(reference));
  };
  return r;
}

}  // namespace corridor::guidance
