#include "dispersions/random_stream.h"

#include <boost/math/distributions/normal.hpp>

#include <fmt/format.h>

#include "core/common/error.h"

namespace corridor::dispersions {
namespace {

// Multipliers and key increments ("Weyl constants") of Philox4x64.
constexpr std::uint64_t kMultiplier0 = 0xD2E7470EE14C6C93ULL;
constexpr std::uint64_t kMultiplier1 = 0xCA5A826395121157ULL;
constexpr std::uint64_t kWeyl0 = 0x9E3779B97F4A7C15ULL;
constexpr std::uint64_t kWeyl1 = 0xBB67AE8584CAA73BULL;
constexpr int kRounds = 10;

// Full 128-bit product of two 64-bit words. GCC and Clang provide a 128-bit
// integer (marked __extension__ so that -Wpedantic accepts it); elsewhere the
// product is assembled from four 32x32-bit partial products. Both give the
// same result.
#if defined(__SIZEOF_INT128__)
__extension__ typedef unsigned __int128 Uint128;
void MultiplyHighLow(std::uint64_t a, std::uint64_t b, std::uint64_t* high, std::uint64_t* low) {
  const Uint128 product = static_cast<Uint128>(a) * b;
  *low = static_cast<std::uint64_t>(product);
  *high = static_cast<std::uint64_t>(product >> 64);
}
#else
void MultiplyHighLow(std::uint64_t a, std::uint64_t b, std::uint64_t* high, std::uint64_t* low) {
  constexpr std::uint64_t kMask32 = 0xFFFFFFFFULL;
  const std::uint64_t a_lo = a & kMask32;
  const std::uint64_t a_hi = a >> 32;
  const std::uint64_t b_lo = b & kMask32;
  const std::uint64_t b_hi = b >> 32;
  const std::uint64_t lo_lo = a_lo * b_lo;
  const std::uint64_t lo_hi = a_lo * b_hi;
  const std::uint64_t hi_lo = a_hi * b_lo;
  const std::uint64_t hi_hi = a_hi * b_hi;
  const std::uint64_t middle = (lo_lo >> 32) + (lo_hi & kMask32) + (hi_lo & kMask32);
  *low = (middle << 32) | (lo_lo & kMask32);
  *high = hi_hi + (lo_hi >> 32) + (hi_lo >> 32) + (middle >> 32);
}
#endif

}  // namespace

PhiloxCounter Philox4x64(const PhiloxCounter& counter, const PhiloxKey& key) {
  PhiloxCounter x = counter;
  PhiloxKey k = key;
  for (int round = 0; round < kRounds; ++round) {
    if (round > 0) {
      k[0] += kWeyl0;
      k[1] += kWeyl1;
    }
    std::uint64_t high0 = 0;
    std::uint64_t low0 = 0;
    std::uint64_t high1 = 0;
    std::uint64_t low1 = 0;
    MultiplyHighLow(kMultiplier0, x[0], &high0, &low0);
    MultiplyHighLow(kMultiplier1, x[2], &high1, &low1);
    x = {high1 ^ x[1] ^ k[0], low1, high0 ^ x[3] ^ k[1], low0};
  }
  return x;
}

double BitsToOpenUnit(std::uint64_t bits) {
  // (bits >> 12) < 2^52, so adding 0.5 and scaling by 2^-52 is exact.
  return (static_cast<double>(bits >> 12) + 0.5) * 0x1p-52;
}

double StandardNormalQuantile(double u) {
  if (!(u > 0.0 && u < 1.0)) {
    throw ApiError(fmt::format("StandardNormalQuantile: u must lie in (0, 1), got {}", u));
  }
  static const boost::math::normal_distribution<double> kStandardNormal(0.0, 1.0);
  // Use the upper-tail form above 1/2 so that both tails keep full relative
  // accuracy (1 - u loses digits, the complement form does not).
  if (u > 0.5) return -boost::math::quantile(kStandardNormal, 1.0 - u);
  return boost::math::quantile(kStandardNormal, u);
}

RandomStream::RandomStream(std::uint64_t seed, std::uint64_t trial, std::uint64_t purpose,
                           std::uint64_t substream)
    : key_{seed, purpose}, trial_(trial), substream_(substream) {}

std::uint64_t RandomStream::BitsAt(std::uint64_t position) const {
  const PhiloxCounter block = Philox4x64({position / 4, trial_, substream_, 0}, key_);
  return block[position % 4];
}

double RandomStream::UniformAt(std::uint64_t position) const {
  return BitsToOpenUnit(BitsAt(position));
}

std::uint64_t RandomStream::NextBits() {
  const std::uint64_t index = position_ / 4;
  if (index != block_index_) {
    block_ = Philox4x64({index, trial_, substream_, 0}, key_);
    block_index_ = index;
  }
  const std::uint64_t bits = block_[position_ % 4];
  ++position_;
  return bits;
}

double RandomStream::NextUniform() { return BitsToOpenUnit(NextBits()); }

double RandomStream::NextNormal() { return StandardNormalQuantile(NextUniform()); }

}  // namespace corridor::dispersions
