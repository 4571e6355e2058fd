// Benchmark of core/plant/plant.cc: one open-loop flight of the benchmark
// mission (1600 s) at a constant bank, for both integration methods.
#include <benchmark/benchmark.h>

#include "core/mission/mission.h"
#include "core/plant/plant.h"

namespace corridor::plant {
namespace {

void BM_OpenLoopFlight(benchmark::State& state) {
  const mission::Mission m =
      mission::LoadMission(std::string(CORRIDOR_SOURCE_DIR) + "/configs/missions/rlv-entry.yaml");
  const models::EntryModel model(m.model);
  PlantOptions options = m.plant;
  options.method = state.range(0) == 0 ? IntegrationMethod::kBdf : IntegrationMethod::kAdams;
  long steps = 0;
  for (auto _ : state) {
    const FlightSummary s =
        Fly(model, {}, options, m.entry, BankCommand::Constant(30.0), m.flight_time_s);
    steps = s.steps;
    benchmark::DoNotOptimize(s);
  }
  state.counters["cvode_steps"] = static_cast<double>(steps);
  state.SetLabel(state.range(0) == 0 ? "bdf" : "adams");
}
BENCHMARK(BM_OpenLoopFlight)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace corridor::plant
