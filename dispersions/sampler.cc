#include "dispersions/sampler.h"

#include <fmt/format.h>

#include <algorithm>

#include "core/common/error.h"
#include "dispersions/random_stream.h"
#include "dispersions/sobol.h"

namespace corridor::dispersions {
namespace {

double ClampOpenUnit(double u) { return std::clamp(u, kMinOpenUnit, kMaxOpenUnit); }

constexpr int kFeistelRounds = 6;

}  // namespace

std::string SamplingMethodName(SamplingMethod method) {
  switch (method) {
    case SamplingMethod::kPseudoRandom:
      return "pseudo_random";
    case SamplingMethod::kLatinHypercube:
      return "latin_hypercube";
    case SamplingMethod::kSobol:
      return "sobol";
  }
  return "unknown";
}

std::optional<SamplingMethod> SamplingMethodFromName(const std::string& name) {
  for (const SamplingMethod m :
       {SamplingMethod::kPseudoRandom, SamplingMethod::kLatinHypercube, SamplingMethod::kSobol}) {
    if (SamplingMethodName(m) == name) return m;
  }
  return std::nullopt;
}

double PseudoRandomSampler::Uniform(std::uint64_t trial, std::size_t dimension) const {
  return RandomStream(seed_, trial, stream_purpose::kScalarSample, dimension).UniformAt(0);
}

LatinHypercubeSampler::LatinHypercubeSampler(std::uint64_t seed, std::uint64_t trials_planned)
    : seed_(seed), trials_planned_(trials_planned), half_bits_(1) {
  if (trials_planned < 1 || trials_planned > (std::uint64_t{1} << 62)) {
    throw ApiError(fmt::format("Latin hypercube sampling needs 1 <= trials_planned <= 2^62, got {}",
                               trials_planned));
  }
  // Smallest even bit count 2h with 2^(2h) >= N (and h >= 1).
  while ((std::uint64_t{1} << (2 * half_bits_)) < trials_planned) ++half_bits_;
}

std::uint64_t LatinHypercubeSampler::Feistel(std::uint64_t x, std::size_t dimension) const {
  const std::uint64_t mask = (std::uint64_t{1} << half_bits_) - 1;
  std::uint64_t left = x >> half_bits_;
  std::uint64_t right = x & mask;
  const PhiloxKey key = {seed_, stream_purpose::kLhsPermutation};
  for (int round = 0; round < kFeistelRounds; ++round) {
    const std::uint64_t f =
        Philox4x64({right, static_cast<std::uint64_t>(round), dimension, 0}, key)[0] & mask;
    const std::uint64_t next_right = left ^ f;
    left = right;
    right = next_right;
  }
  return (left << half_bits_) | right;
}

std::uint64_t LatinHypercubeSampler::Stratum(std::uint64_t trial, std::size_t dimension) const {
  if (trial >= trials_planned_) {
    throw ApiError(fmt::format(
        "Latin hypercube: trial {} is outside the planned {} trials (the design depends on the "
        "planned count)",
        trial, trials_planned_));
  }
  std::uint64_t x = trial;
  do {
    x = Feistel(x, dimension);
  } while (x >= trials_planned_);
  return x;
}

double LatinHypercubeSampler::Uniform(std::uint64_t trial, std::size_t dimension) const {
  const std::uint64_t stratum = Stratum(trial, dimension);
  const double jitter =
      RandomStream(seed_, trial, stream_purpose::kLhsJitter, dimension).UniformAt(0);
  return ClampOpenUnit((static_cast<double>(stratum) + jitter) /
                       static_cast<double>(trials_planned_));
}

ScrambledSobolSampler::ScrambledSobolSampler(std::uint64_t seed) : seed_(seed) {
  static_cast<void>(SobolSequence::Instance());  // build the table now, not in a worker
}

double ScrambledSobolSampler::Uniform(std::uint64_t trial, std::size_t dimension) const {
  const std::uint32_t x = SobolSequence::Instance().PointBits(trial, dimension);
  const PhiloxKey key = {seed_, stream_purpose::kSobolScramble};
  std::uint64_t scrambled = 0;
  std::uint64_t prefix = 0;  // the digits above the current one, unscrambled
  for (int digit = 0; digit < 32; ++digit) {
    const std::uint64_t bit = (x >> (31 - digit)) & 1U;
    const std::uint64_t flip =
        Philox4x64({prefix, static_cast<std::uint64_t>(digit), dimension, 0}, key)[0] & 1U;
    scrambled = (scrambled << 1) | (bit ^ flip);
    prefix = (prefix << 1) | bit;
  }
  // Digits 33..52 below the scrambled ones: uniform, depending on all 32
  // digits above (the continuation of the nested scrambling), then the
  // midpoint of the remaining cell, as BitsToOpenUnit does.
  const std::uint64_t low = Philox4x64({prefix, 32, dimension, 0}, key)[0] >> 44;  // 20 bits
  const std::uint64_t cell = (scrambled << 20) | low;                              // < 2^52
  return ClampOpenUnit((static_cast<double>(cell) + 0.5) * 0x1p-52);
}

std::unique_ptr<UnitSampler> MakeSampler(SamplingMethod method, std::uint64_t seed,
                                         std::uint64_t trials_planned) {
  switch (method) {
    case SamplingMethod::kPseudoRandom:
      return std::make_unique<PseudoRandomSampler>(seed);
    case SamplingMethod::kLatinHypercube:
      return std::make_unique<LatinHypercubeSampler>(seed, trials_planned);
    case SamplingMethod::kSobol:
      return std::make_unique<ScrambledSobolSampler>(seed);
  }
  throw ApiError("MakeSampler: unknown sampling method");
}

}  // namespace corridor::dispersions
