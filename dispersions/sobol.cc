#include "dispersions/sobol.h"

#include <fmt/format.h>

#include <limits>
#include <vector>

#include "core/common/error.h"
#include "dispersions/random_stream.h"

namespace corridor::dispersions {
namespace {

using Directions = std::array<std::uint32_t, 32>;

// Product of two polynomials over GF(2) of degree < degree, reduced modulo
// `polynomial` (of exactly that degree).
std::uint32_t MultiplyModulo(std::uint32_t a, std::uint32_t b, std::uint32_t polynomial,
                             int degree) {
  std::uint32_t result = 0;
  while (b != 0) {
    if ((b & 1U) != 0) result ^= a;
    b >>= 1;
    a <<= 1;
    if (((a >> degree) & 1U) != 0) a ^= polynomial;
  }
  return result;
}

// x^exponent modulo `polynomial`.
std::uint32_t PowerOfX(std::uint64_t exponent, std::uint32_t polynomial, int degree) {
  std::uint32_t base = 2U;  // the polynomial x
  if (((base >> degree) & 1U) != 0) base ^= polynomial;
  std::uint32_t result = 1;
  while (exponent != 0) {
    if ((exponent & 1U) != 0) result = MultiplyModulo(result, base, polynomial, degree);
    base = MultiplyModulo(base, base, polynomial, degree);
    exponent >>= 1;
  }
  return result;
}

// True when `polynomial` (degree `degree`, constant term 1) is primitive:
// x has multiplicative order exactly 2^degree - 1 modulo it. (A reducible
// polynomial has fewer than 2^degree - 1 invertible residues, so this test
// also establishes irreducibility.)
bool IsPrimitive(std::uint32_t polynomial, int degree) {
  const std::uint64_t order = (std::uint64_t{1} << degree) - 1;
  if (PowerOfX(order, polynomial, degree) != 1) return false;
  std::vector<std::uint64_t> prime_factors;
  std::uint64_t rest = order;
  for (std::uint64_t q = 2; q * q <= rest; ++q) {
    if (rest % q != 0) continue;
    prime_factors.push_back(q);
    while (rest % q == 0) rest /= q;
  }
  if (rest > 1) prime_factors.push_back(rest);
  for (const std::uint64_t q : prime_factors) {
    if (PowerOfX(order / q, polynomial, degree) == 1) return false;
  }
  return true;
}

int Degree(std::uint32_t polynomial) {
  int degree = 0;
  while ((polynomial >> (degree + 1)) != 0) ++degree;
  return degree;
}

// Direction numbers from a primitive polynomial and initial odd m_1..m_s by
// the standard recurrence
//   m_i = 2 a_1 m_{i-1} ^ 4 a_2 m_{i-2} ^ ... ^ 2^(s-1) a_(s-1) m_(i-s+1) ^ 2^s m_(i-s) ^ m_(i-s).
Directions BuildDirections(std::uint32_t polynomial, const std::vector<std::uint64_t>& initial) {
  const int s = Degree(polynomial);
  std::array<std::uint64_t, 33> m{};  // 1-based
  for (int i = 1; i <= 32; ++i) {
    if (i <= s) {
      m[static_cast<std::size_t>(i)] = initial[static_cast<std::size_t>(i - 1)];
      continue;
    }
    const std::uint64_t back_s = m[static_cast<std::size_t>(i - s)];
    std::uint64_t value = back_s ^ (back_s << s);
    for (int k = 1; k < s; ++k) {
      if (((polynomial >> (s - k)) & 1U) != 0) value ^= m[static_cast<std::size_t>(i - k)] << k;
    }
    m[static_cast<std::size_t>(i)] = value;
  }
  Directions v{};
  for (int i = 1; i <= 32; ++i) {
    v[static_cast<std::size_t>(i - 1)] =
        static_cast<std::uint32_t>(m[static_cast<std::size_t>(i)] << (32 - i));
  }
  return v;
}

Directions IdentityDirections() {
  Directions v{};
  for (int i = 0; i < 32; ++i) v[static_cast<std::size_t>(i)] = std::uint32_t{1} << (31 - i);
  return v;
}

// Rows of a generating matrix: bit j of row r (r = 0 is the most significant
// output bit) says whether index bit j flips output bit r.
Directions MatrixRows(const Directions& v) {
  Directions rows{};
  for (int r = 0; r < 32; ++r) {
    std::uint32_t row = 0;
    for (int j = 0; j < 32; ++j) row |= ((v[static_cast<std::size_t>(j)] >> (31 - r)) & 1U) << j;
    rows[static_cast<std::size_t>(r)] = row;
  }
  return rows;
}

// True when the given GF(2) vectors are linearly independent.
bool Independent(const std::vector<std::uint32_t>& vectors) {
  std::array<std::uint32_t, 32> basis{};  // basis[b] has highest set bit b
  for (std::uint32_t x : vectors) {
    bool inserted = false;
    for (int b = 31; b >= 0 && !inserted; --b) {
      if (((x >> b) & 1U) == 0) continue;
      auto& slot = basis[static_cast<std::size_t>(b)];
      if (slot == 0) {
        slot = x;
        inserted = true;
      } else {
        x ^= slot;
      }
    }
    if (!inserted) return false;
  }
  return true;
}

// t-value of the first 2^m points of two dimensions given by their matrix
// rows: the smallest t such that for every k1 + k2 = m - t the first k1 rows
// of one matrix and the first k2 rows of the other, restricted to the first m
// columns, are linearly independent.
int PairTValue(const Directions& rows_a, const Directions& rows_b, int m) {
  const std::uint32_t mask = m >= 32 ? ~std::uint32_t{0} : (std::uint32_t{1} << m) - 1U;
  std::vector<std::uint32_t> rows;
  for (int t = 0; t < m; ++t) {
    bool net = true;
    const int k = m - t;
    for (int k1 = 0; k1 <= k && net; ++k1) {
      rows.clear();
      for (int r = 0; r < k1; ++r) rows.push_back(rows_a[static_cast<std::size_t>(r)] & mask);
      for (int r = 0; r < k - k1; ++r) rows.push_back(rows_b[static_cast<std::size_t>(r)] & mask);
      net = Independent(rows);
    }
    if (net) return t;
  }
  return m;
}

// Fixed coordinates of the stream the candidate initial numbers come from
// (unrelated to any campaign seed, so the table never changes).
constexpr std::uint64_t kTableSeed = 0x50B01C0DE5EEDULL;
constexpr std::uint64_t kTablePurpose = 0x7AB1E;
constexpr std::uint64_t kCandidates = 16;

std::vector<std::uint64_t> CandidateInitial(std::size_t dimension, std::uint64_t candidate,
                                            int degree) {
  const RandomStream stream(kTableSeed, dimension, kTablePurpose, candidate);
  std::vector<std::uint64_t> m(static_cast<std::size_t>(degree));
  for (int i = 1; i <= degree; ++i) {
    // Odd and below 2^i: 2 * (uniform integer below 2^(i-1)) + 1.
    const std::uint64_t half_range = std::uint64_t{1} << (i - 1);
    m[static_cast<std::size_t>(i - 1)] =
        2 * (stream.BitsAt(static_cast<std::uint64_t>(i)) % half_range) + 1;
  }
  return m;
}

}  // namespace

SobolSequence::SobolSequence() {
  directions_[0] = IdentityDirections();
  polynomials_[0] = 0;
  std::vector<Directions> rows;  // matrix rows of the searched dimensions
  rows.push_back(MatrixRows(directions_[0]));
  std::size_t dimension = 1;
  for (int degree = 1; dimension < kMaxDimensions; ++degree) {
    const std::uint32_t first = (std::uint32_t{1} << degree) | 1U;
    const std::uint32_t end = std::uint32_t{1} << (degree + 1);
    for (std::uint32_t p = first; p < end && dimension < kMaxDimensions; p += 2) {
      if (!IsPrimitive(p, degree)) continue;
      polynomials_[dimension] = p;
      const bool search = dimension < kSearchedDimensions && degree > 1;
      const std::uint64_t candidates = search ? kCandidates : 1;
      long best_score = std::numeric_limits<long>::max();
      for (std::uint64_t c = 0; c < candidates; ++c) {
        const Directions v = BuildDirections(p, CandidateInitial(dimension, c, degree));
        long score = 0;
        if (search) {
          const Directions candidate_rows = MatrixRows(v);
          for (std::size_t e = 0; e < dimension && score < best_score; ++e) {
            for (int m = 1; m <= kSearchedLog2Points; ++m) {
              score += PairTValue(rows[e], candidate_rows, m);
            }
          }
        }
        if (score < best_score) {
          best_score = score;
          directions_[dimension] = v;
        }
      }
      if (dimension < kSearchedDimensions) rows.push_back(MatrixRows(directions_[dimension]));
      ++dimension;
    }
  }
}

const SobolSequence& SobolSequence::Instance() {
  static const SobolSequence kInstance;
  return kInstance;
}

std::uint32_t SobolSequence::PointBits(std::uint64_t index, std::size_t dimension) const {
  if (dimension >= kMaxDimensions) {
    throw ApiError(fmt::format("Sobol dimension {} out of range (at most {} dimensions)", dimension,
                               kMaxDimensions));
  }
  if (index >= kMaxPoints) {
    throw ApiError(fmt::format("Sobol index {} out of range (below 2^32)", index));
  }
  const Directions& v = directions_[dimension];
  std::uint64_t gray = index ^ (index >> 1);
  std::uint32_t x = 0;
  for (std::size_t bit = 0; gray != 0; ++bit, gray >>= 1) {
    if ((gray & 1U) != 0) x ^= v[bit];
  }
  return x;
}

double SobolSequence::Point(std::uint64_t index, std::size_t dimension) const {
  return static_cast<double>(PointBits(index, dimension)) * 0x1p-32;
}

const std::array<std::uint32_t, 32>& SobolSequence::DirectionNumbers(std::size_t dimension) const {
  if (dimension >= kMaxDimensions) throw ApiError("Sobol dimension out of range");
  return directions_[dimension];
}

std::uint32_t SobolSequence::Polynomial(std::size_t dimension) const {
  if (dimension >= kMaxDimensions) throw ApiError("Sobol dimension out of range");
  return polynomials_[dimension];
}

int SobolPairTValue(std::size_t dimension_a, std::size_t dimension_b, int log2_points) {
  if (log2_points < 1 || log2_points > 32) throw ApiError("SobolPairTValue: log2_points in 1..32");
  const SobolSequence& sobol = SobolSequence::Instance();
  return PairTValue(MatrixRows(sobol.DirectionNumbers(dimension_a)),
                    MatrixRows(sobol.DirectionNumbers(dimension_b)), log2_points);
}

}  // namespace corridor::dispersions
