// Benchmark of core/guidance/closed_loop.cc: time per guidance cycle (the
// reference SOCP of online guidance and the tracking QCQP) across a flight
// under the Table 6.1 case 1 dispersions (offline: arg 0, online: arg 1), and
// online for an out-of-reach target (arg 2: the Table 6.1 online campaign's
// trial 122, whose cycles re-plan after failed tracking QCQPs). The second
// argument is intervals_per_cycle: 20 (the default, the printed grid) or 10
// (a coarser grid, docs/performance.md), so that both are measured in one run.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <string>

#include "core/guidance/closed_loop.h"
#include "core/setup/mission_file.h"
#include "montecarlo/campaign.h"

namespace corridor::guidance {
namespace {

void BM_GuidedFlight(benchmark::State& state) {
  const bool online = state.range(0) >= 1;
  const bool out_of_reach = state.range(0) == 2;
  static const setup::MissionFile file =
      setup::LoadMissionFile(std::string(CORRIDOR_SOURCE_DIR) + "/configs/missions/rlv-entry.yaml");
  static const mission::Mission& m = file.mission;
  static const auto model = std::make_shared<const models::EntryModel>(m.model);
  ClosedLoopSettings settings;
  settings.intervals_per_cycle = static_cast<int>(state.range(1));
  settings.reference = file.optimizer;
  static const scp::NodeTrajectory reference = OptimizeReference(m, *model, settings.reference);
  const ClosedLoopGuidance g(m, model, settings, online, reference);
  TrialSetup setup;
  setup.initial_state = m.entry;
  setup.environment.density_multiplier = 1.05;
  setup.environment.lift_multiplier = 1.05;
  setup.environment.drag_multiplier = 1.05;
  if (out_of_reach) {  // that trial, sampled from (seed, index) as the campaign does
    static const montecarlo::CampaignConfig campaign = montecarlo::LoadCampaign(
        std::string(CORRIDOR_SOURCE_DIR) + "/configs/campaigns/table6-1-online.yaml");
    setup = montecarlo::MakeTrialSetup(
        campaign, campaign.dispersions.Sample(campaign.seed, 122,
                                              static_cast<std::uint64_t>(campaign.trials)));
  }
  TrialOutcome o;
  for (auto _ : state) {
    o = g.Fly(setup);
    benchmark::DoNotOptimize(o);
  }
  double ref_max = 0, ref_total = 0, trk_max = 0, trk_total = 0, first = 0, cycle_max = 0;
  double recoveries = 0;
  for (const CycleRecord& c : o.cycles) {
    cycle_max = std::max(cycle_max, c.reference_solve_s + c.tracking_solve_s);
    if (c.reference_status.rfind("recovery_", 0) == 0) recoveries += 1;
    ref_max = std::max(ref_max, c.reference_solve_s);
    trk_max = std::max(trk_max, c.tracking_solve_s);
    ref_total += c.reference_solve_s;
    trk_total += c.tracking_solve_s;
  }
  if (!o.cycles.empty())
    first = o.cycles.front().reference_solve_s + o.cycles.front().tracking_solve_s;
  const double n = std::max<double>(1.0, static_cast<double>(o.cycles.size()));
  state.counters["cycles"] = n;
  state.counters["first_cycle_s"] = first;
  state.counters["mean_cycle_s"] = (ref_total + trk_total) / n;
  state.counters["max_reference_s"] = ref_max;
  state.counters["max_tracking_s"] = trk_max;
  state.counters["max_cycle_s"] = cycle_max;
  state.counters["recovery_cycles"] = recoveries;
  state.SetLabel(
      std::string(out_of_reach ? "online, out of reach" : (online ? "online" : "offline")) + ", " +
      std::to_string(settings.intervals_per_cycle) + " intervals per cycle");
}
BENCHMARK(BM_GuidedFlight)
    ->ArgsProduct({{0, 1, 2}, {20, 10}})
    ->Unit(benchmark::kSecond)
    ->Iterations(1);

}  // namespace
}  // namespace corridor::guidance
