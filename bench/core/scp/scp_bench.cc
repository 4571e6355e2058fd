// Benchmark of core/scp/scp.cc: wall time per optimization and per SOCP for
// each row of the published results table (Wang 2018, chapter 5), at N = 200.
#include <benchmark/benchmark.h>

#include "core/scp/scp.h"

namespace corridor::scp {
namespace {

void BM_Optimize(benchmark::State& state, Objective objective, Algorithm algorithm) {
  const mission::Mission m =
      mission::LoadMission(std::string(CORRIDOR_SOURCE_DIR) + "/configs/missions/rlv-entry.yaml");
  const models::EntryModel model(m.model);
  const ScpProblem problem = ProblemFromMission(m, model.scaling());
  ScpSettings settings;
  settings.objective = objective;
  settings.algorithm = algorithm;
  ScpResult r;
  for (auto _ : state) {
    r = Optimize(model, problem, settings);
    benchmark::DoNotOptimize(r);
  }
  state.counters["scp_iterations"] = r.iterations;
  state.counters["socp_solves"] = r.socp_solves;
  state.counters["s_per_socp"] = r.solver_time_s / std::max(1, r.socp_solves);
  state.counters["objective"] = r.objective_value;
  state.counters["converged"] = r.converged() ? 1 : 0;
}
BENCHMARK_CAPTURE(BM_Optimize, min_final_speed_basic, Objective::kMinFinalSpeed, Algorithm::kBasic)
    ->Unit(benchmark::kSecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(BM_Optimize, min_heat_load_basic, Objective::kMinHeatLoad, Algorithm::kBasic)
    ->Unit(benchmark::kSecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(BM_Optimize, max_final_speed_line_search, Objective::kMaxFinalSpeed,
                  Algorithm::kLineSearch)
    ->Unit(benchmark::kSecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(BM_Optimize, max_final_speed_trust_region, Objective::kMaxFinalSpeed,
                  Algorithm::kTrustRegion)
    ->Unit(benchmark::kSecond)
    ->Iterations(1);

}  // namespace
}  // namespace corridor::scp
