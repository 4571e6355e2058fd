#include "dispersions/saltelli_design.h"

#include <fmt/format.h>

#include "core/common/error.h"
#include "dispersions/sobol.h"

namespace corridor::dispersions {

SaltelliDesign::SaltelliDesign(std::uint64_t base_samples, std::size_t dimensions)
    : base_samples_(base_samples), dimensions_(dimensions) {
  if (base_samples < 1) {
    throw ApiError("Saltelli design: base_samples must be at least 1");
  }
  if (dimensions < 1 || dimensions > SobolSequence::kMaxDimensions / 2) {
    throw ApiError(fmt::format("Saltelli design: needs 1 to {} sampled inputs, got {}",
                               SobolSequence::kMaxDimensions / 2, dimensions));
  }
}

DesignCoordinates SaltelliDesign::Locate(std::uint64_t trial) const {
  DesignCoordinates c;
  c.row = trial / group_size();
  c.matrix = static_cast<std::int64_t>(trial % group_size());
  return c;
}

std::uint64_t SaltelliDesign::TrialOf(std::uint64_t row, std::int64_t matrix) const {
  if (matrix < 0 || static_cast<std::uint64_t>(matrix) >= group_size()) {
    throw ApiError(
        fmt::format("Saltelli design: matrix {} is not in [0, {})", matrix, group_size()));
  }
  return row * group_size() + static_cast<std::uint64_t>(matrix);
}

bool SaltelliDesign::TakesColumnFromB(std::uint64_t trial, std::size_t dimension) const {
  const std::int64_t m = Locate(trial).matrix;
  return m == 1 || m == 2 + static_cast<std::int64_t>(dimension);
}

double SaltelliDesign::Uniform(const UnitSampler& base, std::uint64_t trial,
                               std::size_t dimension) const {
  if (dimension >= dimensions_) {
    throw ApiError(
        fmt::format("Saltelli design: column {} is not in [0, {})", dimension, dimensions_));
  }
  const std::uint64_t row = Locate(trial).row;
  return base.Uniform(row,
                      TakesColumnFromB(trial, dimension) ? dimensions_ + dimension : dimension);
}

}  // namespace corridor::dispersions
