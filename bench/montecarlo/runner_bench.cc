// Campaign throughput (trials per second) of open-loop Table 6.1 campaigns at
// 1 and 2 threads, and peak resident memory against the number of trials.
//
//   ./build/bench/bench_montecarlo --benchmark_counters_tabular=true
//
// Parallel efficiency is trials_per_s(2 threads) / (2 x trials_per_s(1
// thread)). peak_rss_MiB is getrusage's maximum resident set of the whole
// process so far; the benchmarks run in increasing trial counts, so a
// constant value shows that memory does not grow with the campaign.
#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "montecarlo/campaign.h"
#include "montecarlo/runner.h"

namespace corridor::montecarlo {
namespace {

namespace fs = std::filesystem;

// A Table 6.1 campaign on the shipped mission, written to a scratch folder.
const CampaignConfig& Campaign(const std::string& retention) {
  static std::map<std::string, CampaignConfig> cache;
  auto it = cache.find(retention);
  if (it != cache.end()) return it->second;
  const fs::path dir =
      fs::temp_directory_path() / ("corridor-bench-mc-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ostringstream s;
  s << "mission: " << CORRIDOR_SOURCE_DIR << "/configs/missions/rlv-entry.yaml\n"
    << "guidance: {mode: open-loop, bank_deg: 40}\ntrials: 100\nseed: 1\n"
    << "dispersions:\n  sampling: latin_hypercube\n"
    << "  initial_altitude_m: {distribution: uniform, min: -200, max: 200}\n"
    << "  initial_speed_m_s: {distribution: uniform, min: -20, max: 20}\n"
    << "  density: {distribution: uniform, min: -5, max: 5, unit: percent}\n"
    << "  cl: {distribution: uniform, min: -5, max: 5, unit: percent}\n"
    << "  cd: {distribution: uniform, min: -5, max: 5, unit: percent}\n"
    << "retention: " << retention << "\n";
  const fs::path path = dir / "campaign.yaml";
  std::ofstream(path) << s.str();
  return cache.emplace(retention, LoadCampaign(path.string())).first->second;
}

double PeakRssMiB() {
  rusage u{};
  ::getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

void RunBench(benchmark::State& state, const std::string& retention) {
  const CampaignConfig& c = Campaign(retention);
  RunOptions o;
  o.threads = static_cast<int>(state.range(0));
  o.trials = state.range(1);
  o.progress = false;
  o.out_path =
      (fs::temp_directory_path() / ("corridor-bench-mc-" + std::to_string(::getpid())) / "store.h5")
          .string();
  std::int64_t trials = 0;
  for (auto _ : state) {
    const RunResult r = RunCampaign(c, o);
    trials += r.trials_flown;
  }
  state.counters["trials_per_s"] =
      benchmark::Counter(static_cast<double>(trials), benchmark::Counter::kIsRate);
  state.counters["peak_rss_MiB"] = PeakRssMiB();
  state.SetLabel("retention " + retention);
}

void BM_OpenLoopCampaign(benchmark::State& state) { RunBench(state, "{every: 100}"); }
BENCHMARK(BM_OpenLoopCampaign)
    ->ArgsProduct({{1, 2}, {200}})
    ->ArgNames({"threads", "trials"})
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(1);

// Memory against campaign size (every trajectory kept in the store, so the
// writer streams far more data than it holds).
void BM_MemoryVsTrials(benchmark::State& state) { RunBench(state, "all"); }
BENCHMARK(BM_MemoryVsTrials)
    ->ArgsProduct({{2}, {100, 400, 1600}})
    ->ArgNames({"threads", "trials"})
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(1);

}  // namespace
}  // namespace corridor::montecarlo
