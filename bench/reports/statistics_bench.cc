// Cost of the report statistics on campaign-sized samples.

#include <benchmark/benchmark.h>

#include <cstdint>
#include <random>
#include <vector>

#include "reports/confidence.h"
#include "reports/hypothesis.h"
#include "reports/statistics.h"

namespace corridor::reports {
namespace {

std::vector<double> NormalSample(std::size_t n, double mean, std::uint32_t seed) {
  std::mt19937_64 gen(seed);
  std::normal_distribution<double> dist(mean, 1.0);
  std::vector<double> x(n);
  for (double& v : x) v = dist(gen);
  return x;
}

void BM_Summarize(benchmark::State& state) {
  const std::vector<double> x = NormalSample(static_cast<std::size_t>(state.range(0)), 0.0, 1);
  for (auto _ : state) benchmark::DoNotOptimize(Summarize(x));
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_Summarize)->Arg(1000)->Arg(100000);

// A statistic of two samples of range(0) values each, the second one's mean
// shifted by `shift` standard deviations.
template <typename Statistic>
void BM_TwoSamples(benchmark::State& state, Statistic statistic, double shift,
                   std::uint32_t first_seed) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const std::vector<double> x = NormalSample(n, 0.0, first_seed);
  const std::vector<double> y = NormalSample(n, shift, first_seed + 1);
  for (auto _ : state) benchmark::DoNotOptimize(statistic(x, y));
}
BENCHMARK_CAPTURE(BM_TwoSamples, Spearman, &Spearman, 0.0, 2)->Arg(10000);
BENCHMARK_CAPTURE(BM_TwoSamples, MannWhitney, &MannWhitneyU, 0.1, 4)->Arg(10000);

// range(0) values per sample; range(1) the candidate's mean shift in tenths
// of a standard deviation. The exact p-value costs about 2 D n^2 steps, so a
// large shift (large D) is the expensive case.
void BM_KolmogorovSmirnov(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const std::vector<double> b = NormalSample(n, 0.0, 6);
  const std::vector<double> c = NormalSample(n, 0.1 * static_cast<double>(state.range(1)), 7);
  for (auto _ : state) benchmark::DoNotOptimize(KsTwoSample(b, c));
  state.counters["D"] = KsTwoSample(b, c).statistic;
}
BENCHMARK(BM_KolmogorovSmirnov)->Args({10000, 1})->Args({10000, 20})->Args({10001, 20});

void BM_FisherExact(benchmark::State& state) {
  const auto n = static_cast<std::uint64_t>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(FisherExactTest(n / 50, n, n / 40, n));
}
BENCHMARK(BM_FisherExact)->Arg(1000)->Arg(40000)->Arg(200000);

void BM_ClopperPearson(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(ClopperPearson(9973, 10000, 0.95));
}
BENCHMARK(BM_ClopperPearson);

void BM_DemonstrationTrials(benchmark::State& state) {
  const auto failures = static_cast<std::uint64_t>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(DemonstrationTrials(0.9973, 0.95, failures));
}
BENCHMARK(BM_DemonstrationTrials)->Arg(0)->Arg(10);

}  // namespace
}  // namespace corridor::reports
