#pragma once
// Open-loop guidance: a fixed bank command (a constant, or the optimized
// reference's bank history) flown without feedback.

#include <memory>
#include <optional>

#include "core/guidance/guidance.h"
#include "core/guidance/registry.h"
#include "core/scp/scp.h"

namespace corridor::guidance {

class OpenLoopGuidance final : public Guidance {
 public:
  OpenLoopGuidance(const mission::Mission& mission, std::shared_ptr<const models::EntryModel> model,
                   plant::BankCommand command);
  std::string Name() const override { return "open-loop"; }
  // One cycle over the whole flight, to the plant's end time.
  CycleSchedule Schedule(const TrialSetup& setup) const override;
  std::unique_ptr<TrialLaw> Start(const TrialSetup& setup) const override;
  bool FollowsMissionChange() const override { return false; }

 private:
  plant::BankCommand command_;
};

// `guidance: {mode: open-loop, bank_deg: B}`: the constant bank B in
// [-180, 180] deg; without bank_deg, the bank history of the reference
// optimized with the mission's optimizer settings (`objective` may override
// its objective, as for closed-loop guidance).
struct OpenLoopSettings final : LawSettings {
  std::optional<double> bank_deg;
  scp::ScpSettings reference;
};

}  // namespace corridor::guidance
