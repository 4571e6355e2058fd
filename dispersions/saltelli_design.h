#pragma once
// The Saltelli sampling design behind variance-based (Sobol') sensitivity
// indices (Saltelli et al., "Variance based sensitivity analysis of model
// output", Comput. Phys. Commun. 181, 2010).
//
// The design has two independent N x d matrices A and B of unit-hypercube
// points and, for each design column i, the matrix A_B^(i): A with its
// column i taken from B. Row j of all d + 2 matrices forms row group j, and
// the groups are laid out one after the other:
//
//   trial = j (d + 2) + m,  m = 0 for A, 1 for B, 2 + i for A_B^(i).
//
// So every trial's design coordinates (its matrix m and row j) follow from
// its index alone, and the first k (d + 2) trials are themselves a complete
// design of k rows: a campaign stopped early still holds whole groups.
//
// Row j of A is point j of a base sampler in dimensions 0 .. d - 1, row j of
// B the same point in dimensions d .. 2d - 1; a trial's uniforms are thus a
// pure function of (seed, trial), as every sampler's are. The base sampler
// must be extendable in its points (pseudo-random or scrambled Sobol; the
// Latin hypercube depends on the planned count and is not accepted), so rows
// beyond N are valid further rows of the same design.

#include <cstddef>
#include <cstdint>

#include "dispersions/sampler.h"

namespace corridor::dispersions {

// Where a trial sits in a Saltelli design.
struct DesignCoordinates {
  // 0 for A, 1 for B, 2 + i for A_B^(i).
  std::int64_t matrix = 0;
  // The row j, which is also the row group.
  std::uint64_t row = 0;
};

class SaltelliDesign {
 public:
  // ApiError unless base_samples >= 1 and 1 <= dimensions <=
  // SobolSequence::kMaxDimensions / 2.
  SaltelliDesign(std::uint64_t base_samples, std::size_t dimensions);

  // N, the planned rows of A and of B.
  std::uint64_t base_samples() const { return base_samples_; }
  // d, the design columns (the sampled inputs).
  std::size_t dimensions() const { return dimensions_; }
  // d + 2, the trials of one row group.
  std::uint64_t group_size() const { return dimensions_ + 2; }
  // N (d + 2), the trials of the planned design.
  std::uint64_t trials() const { return base_samples_ * group_size(); }

  // The coordinates of a trial (any index: rows beyond N continue the design).
  DesignCoordinates Locate(std::uint64_t trial) const;
  // The trial of matrix m (0 A, 1 B, 2 + i A_B^(i)) in row j. ApiError when
  // m >= d + 2.
  std::uint64_t TrialOf(std::uint64_t row, std::int64_t matrix) const;
  // True when design column `dimension` of the trial is taken from B.
  bool TakesColumnFromB(std::uint64_t trial, std::size_t dimension) const;
  // The trial's uniform in design column `dimension` (< d; ApiError
  // otherwise), drawn from `base` as described at the top.
  double Uniform(const UnitSampler& base, std::uint64_t trial, std::size_t dimension) const;

  // The design's name in campaign files and stores: "saltelli".
  static const char* Name() { return "saltelli"; }

 private:
  std::uint64_t base_samples_;
  std::size_t dimensions_;
};

}  // namespace corridor::dispersions
