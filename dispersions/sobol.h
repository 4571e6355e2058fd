#pragma once
// The Sobol low-discrepancy sequence in base 2, unscrambled.
//
// Direction numbers. Corridor does not ship the published Joe-Kuo tables.
// Instead dimension 1 is the van der Corput sequence (identity generating
// matrix) and dimension d >= 2 uses the (d-1)-th primitive polynomial over
// GF(2), enumerated programmatically in order of degree and, within a degree,
// of the integer formed by its coefficient bits (x+1, x^2+x+1, x^3+x+1,
// x^3+x^2+1, ...); primitivity is verified by checking that x has order
// 2^s - 1 modulo the polynomial. The s initial direction integers m_1..m_s of
// a degree-s polynomial are odd with m_i < 2^i (the validity condition); for
// dimensions 3..kSearchedDimensions they are chosen among a fixed set of
// candidates, drawn from a fixed Philox stream, as the candidate whose
// two-dimensional projections with all earlier dimensions have the smallest
// summed t-value over the first 2^m points, m = 1..kSearchedLog2Points (the
// quality measure Joe and Kuo optimized); later dimensions take the first
// candidate. Dimensions 1 and 2 have no freedom (m_1 = 1) and coincide with
// every standard Sobol implementation. The table depends on nothing else, so
// the sequence is the same in every run and on every machine.
//
// Points are generated in Gray-code order (the Antonov-Saleev ordering used
// by most libraries), so point k of dimension d is the XOR of the direction
// numbers selected by the bits of k ^ (k >> 1). Any point can be computed on
// its own.

#include <array>
#include <cstddef>
#include <cstdint>

namespace corridor::dispersions {

class SobolSequence {
 public:
  // Dimensions supported (0-based dimension indices 0 .. kMaxDimensions - 1).
  static constexpr std::size_t kMaxDimensions = 1024;
  // Points supported: indices 0 .. 2^32 - 1 (32-bit direction numbers).
  static constexpr std::uint64_t kMaxPoints = std::uint64_t{1} << 32;
  static constexpr std::size_t kSearchedDimensions = 48;
  static constexpr int kSearchedLog2Points = 10;

  // The shared table, built on first use (thread-safe) and immutable after.
  static const SobolSequence& Instance();

  // Point `index` of dimension `dimension` as a 32-bit binary fraction
  // (the value is result / 2^32). ApiError when either is out of range.
  std::uint32_t PointBits(std::uint64_t index, std::size_t dimension) const;
  // The same as a double in [0, 1).
  double Point(std::uint64_t index, std::size_t dimension) const;

  // Direction numbers v_1..v_32 of a dimension, v_j in the top j bits.
  const std::array<std::uint32_t, 32>& DirectionNumbers(std::size_t dimension) const;
  // The primitive polynomial of a dimension as coefficient bits (bit s is the
  // leading x^s term, bit 0 the constant); 0 for dimension 0 (identity).
  std::uint32_t Polynomial(std::size_t dimension) const;

  SobolSequence(const SobolSequence&) = delete;
  SobolSequence& operator=(const SobolSequence&) = delete;

 private:
  SobolSequence();

  std::array<std::array<std::uint32_t, 32>, kMaxDimensions> directions_{};
  std::array<std::uint32_t, kMaxDimensions> polynomials_{};
};

// Smallest t such that the first 2^log2_points points of the two given
// dimensions form a (t, log2_points, 2)-net in base 2 (0 is perfect). Exposed
// for tests and for documenting the quality of the table.
int SobolPairTValue(std::size_t dimension_a, std::size_t dimension_b, int log2_points);

}  // namespace corridor::dispersions
