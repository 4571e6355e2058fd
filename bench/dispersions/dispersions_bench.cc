// Cost of drawing random numbers and trial inputs. A campaign draws one
// TrialInputs per trial and one navigation error per guidance cycle, so these
// should stay far below the cost of flying a trial.

#include <benchmark/benchmark.h>

#include "dispersions/dispersion_set.h"
#include "dispersions/random_stream.h"
#include "dispersions/sampler.h"

namespace corridor::dispersions {
namespace {

void BM_Philox4x64(benchmark::State& state) {
  PhiloxCounter counter = {0, 1, 2, 3};
  for (auto _ : state) {
    counter = Philox4x64(counter, {42, 7});
    benchmark::DoNotOptimize(counter);
  }
}
BENCHMARK(BM_Philox4x64);

void BM_StreamNormal(benchmark::State& state) {
  RandomStream stream(42, 0, stream_purpose::kGroup, 0);
  for (auto _ : state) benchmark::DoNotOptimize(stream.NextNormal());
}
BENCHMARK(BM_StreamNormal);

void BM_SamplerUniform(benchmark::State& state) {
  const auto method = static_cast<SamplingMethod>(state.range(0));
  const auto sampler = MakeSampler(method, 42, 1 << 20);
  std::uint64_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(sampler->Uniform(k, 3));
    k = (k + 1) & ((1 << 20) - 1);
  }
  state.SetLabel(SamplingMethodName(method));
}
BENCHMARK(BM_SamplerUniform)->Arg(0)->Arg(1)->Arg(2);

void BM_Table61Sample(benchmark::State& state) {
  const DispersionSet set = Table61(static_cast<SamplingMethod>(state.range(0)));
  std::uint64_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(set.Sample(42, k, 1 << 20));
    k = (k + 1) & ((1 << 20) - 1);
  }
  state.SetLabel(SamplingMethodName(set.sampling_method()));
}
BENCHMARK(BM_Table61Sample)->Arg(0)->Arg(1)->Arg(2);

void BM_DensityProfile(benchmark::State& state) {
  DensityProfileSettings settings;
  settings.sigma_bottom = 0.01;
  settings.sigma_top = 0.08;
  const DensityProfileModel model(settings);
  std::uint64_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(model.Sample(0.0, 42, k++));
}
BENCHMARK(BM_DensityProfile);

}  // namespace
}  // namespace corridor::dispersions
