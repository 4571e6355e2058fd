#pragma once
// Counter-based random numbers for Monte Carlo campaigns.
//
// Every random number a campaign uses is a pure function of (campaign seed,
// trial index, purpose, substream, position in the stream). Nothing depends
// on how many threads run, in which order trials are drawn, or whether a
// campaign was resumed: a trial can be re-drawn alone and gets the same
// numbers.
//
// The generator is Philox4x64-10 (Salmon, Moraes, Dror and Shaw, "Parallel
// random numbers: as easy as 1, 2, 3", SC 2011), written from the published
// description: a 10-round keyed bijection of a 256-bit counter. The key holds
// (seed, purpose) and the counter holds (block index, trial, substream, 0), so
// distinct streams never share a block.

#include <array>
#include <cstdint>

namespace corridor::dispersions {

// One Philox4x64 block: four 64-bit words.
using PhiloxCounter = std::array<std::uint64_t, 4>;
using PhiloxKey = std::array<std::uint64_t, 2>;

// Applies Philox4x64 with 10 rounds to `counter` under `key`. For a fixed key
// this is a bijection of the 256-bit counter space.
PhiloxCounter Philox4x64(const PhiloxCounter& counter, const PhiloxKey& key);

// Purposes of the streams Corridor draws. Each purpose has its own key, so
// streams of different purposes are independent whatever their other
// coordinates. Values from 1000 upwards are free for other components.
namespace stream_purpose {
inline constexpr std::uint64_t kScalarSample = 1;  // pseudo-random sampler, substream = dimension
inline constexpr std::uint64_t kLhsJitter = 2;     // Latin hypercube jitter, substream = dimension
inline constexpr std::uint64_t kLhsPermutation = 3;  // Latin hypercube permutations (trial unused)
inline constexpr std::uint64_t kSobolScramble = 4;   // Sobol scrambling (trial unused)
inline constexpr std::uint64_t kGroup = 5;           // multivariate groups, substream = group index
inline constexpr std::uint64_t kDensityProfile = 6;  // density profile process
inline constexpr std::uint64_t kNavigation = 7;      // navigation errors, substream = cycle
}  // namespace stream_purpose

// Converts 64 random bits to a double strictly inside (0, 1): the top 52 bits
// select one of 2^52 equal cells and the value is the cell's midpoint, so the
// smallest result is 2^-53, the largest 1 - 2^-53, and the set of values is
// symmetric about 1/2.
double BitsToOpenUnit(std::uint64_t bits);

// Smallest and largest values BitsToOpenUnit can return. Samplers clamp to
// this range so that every uniform they produce has a finite normal quantile.
inline constexpr double kMinOpenUnit = 0x1p-53;
inline constexpr double kMaxOpenUnit = 1.0 - 0x1p-53;

// Standard normal quantile (inverse CDF) of u in (0, 1). Every normal draw in
// Corridor goes through this function, so stratified and quasi-random
// uniforms map to normals the same way as pseudo-random ones. Throws ApiError
// unless 0 < u < 1.
double StandardNormalQuantile(double u);

// A sequential view of one stream (seed, trial, purpose, substream). Copies
// are independent cursors over the same numbers. A stream is a small value:
// make one where it is needed; it is not meant to be shared between threads.
class RandomStream {
 public:
  RandomStream(std::uint64_t seed, std::uint64_t trial, std::uint64_t purpose,
               std::uint64_t substream);

  // The next 64 random bits. Stream position p (0-based) is word p % 4 of the
  // Philox block with counter (p / 4, trial, substream, 0).
  std::uint64_t NextBits();
  // The next uniform in (0, 1), from one word (see BitsToOpenUnit).
  double NextUniform();
  // The next standard normal: StandardNormalQuantile(NextUniform()).
  double NextNormal();

  // Word `position` of this stream, without moving the cursor.
  std::uint64_t BitsAt(std::uint64_t position) const;
  // Uniform number `position` of this stream, without moving the cursor.
  double UniformAt(std::uint64_t position) const;

 private:
  PhiloxKey key_;
  std::uint64_t trial_;
  std::uint64_t substream_;
  std::uint64_t position_ = 0;
  PhiloxCounter block_{};
  std::uint64_t block_index_ = ~std::uint64_t{0};  // index of the block cached in block_
};

}  // namespace corridor::dispersions
