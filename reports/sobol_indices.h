#pragma once
// Variance-based (Sobol') sensitivity indices from a Saltelli design
// (dispersions/saltelli_design.h): for an output f and N design rows, the
// values f(A)_j, f(B)_j and f(A_B^(i))_j, j = 1..N, i = 1..d.
//
//  - V, the output's variance: the variance (divisor 2N) of the 2N values
//    f(A)_j and f(B)_j together.
//  - First-order index of input i (Saltelli et al. 2010, their table 2,
//    estimator b):  S_i = (1/N) sum_j (f(B)_j - m) (f(A_B^(i))_j - f(A)_j) / V,
//    the share of V that input i explains alone. m is the mean of the 2N
//    values f(A)_j, f(B)_j: subtracting it (as scipy.stats.sobol_indices
//    does) leaves the expectation unchanged but keeps an output whose mean
//    is large against its spread (a margin of 0.2 +- 0.01) from drowning
//    the estimate in noise, and makes the indices invariant under a shift
//    of the output.
//  - Total index of input i (Jansen 1999; Saltelli et al. 2010, table 2,
//    estimator f):  S_Ti = (1/(2N)) sum_j (f(A)_j - f(A_B^(i))_j)^2 / V,
//    the share of V that involves input i, alone or with others.
//
// S_Ti >= S_i in expectation, sum_i S_i <= 1, and S_Ti - S_i is the share of
// interactions. The estimates are noisy for small N (S_i can come out
// slightly negative); the bootstrap intervals say how noisy: the N rows are
// resampled with replacement `bootstrap_resamples` times and the interval is
// the percentile interval (numpy's linear percentile) of the resampled
// estimates at the given confidence.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace corridor::reports {

// An output over a Saltelli design: a[j] = f(A)_j, b[j] = f(B)_j and
// ab[i][j] = f(A_B^(i))_j, every vector of the same length N.
struct SaltelliOutputs {
  std::vector<double> a;
  std::vector<double> b;
  std::vector<std::vector<double>> ab;
};

struct SobolOptions {
  std::size_t bootstrap_resamples = 1000;
  // Of the bootstrap percentile intervals; strictly between 0 and 1.
  double confidence = 0.95;
  // The bootstrap's resampling is a pure function of this seed, so a report
  // is reproducible.
  std::uint64_t bootstrap_seed = 20100101;
};

struct SobolIndex {
  double estimate = 0.0;
  double lower = 0.0;  // bootstrap percentile interval
  double upper = 0.0;
};

struct SobolIndices {
  std::size_t rows = 0;   // N
  double variance = 0.0;  // V
  // One per input, in the order of SaltelliOutputs::ab. All NaN when V is 0
  // or N < 2 (no index is defined).
  std::vector<SobolIndex> first_order;
  std::vector<SobolIndex> total;
};

// The indices and their bootstrap intervals. Throws ApiError when the
// vectors' lengths differ, ab is empty, a value is not finite, or an option
// is out of range (no resamples, confidence outside (0, 1)).
SobolIndices EstimateSobolIndices(const SaltelliOutputs& outputs, const SobolOptions& options = {});

}  // namespace corridor::reports
