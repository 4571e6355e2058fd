#include "dispersions/density_profile.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/common/error.h"
#include "dispersions/random_stream.h"

namespace corridor::dispersions {

double DensityProfile::MultiplierAt(double query_altitude_m) const {
  if (altitude_m.empty()) return 1.0;
  if (altitude_m.size() == 1 || query_altitude_m <= altitude_m.front()) return multiplier.front();
  if (query_altitude_m >= altitude_m.back()) return multiplier.back();
  // Uniform grid: locate the interval directly.
  const double step = altitude_m[1] - altitude_m[0];
  const double position = (query_altitude_m - altitude_m.front()) / step;
  const std::size_t last = altitude_m.size() - 1;
  const std::size_t i = std::min(static_cast<std::size_t>(position), last - 1);
  const double fraction = std::clamp(position - static_cast<double>(i), 0.0, 1.0);
  return multiplier[i] + fraction * (multiplier[i + 1] - multiplier[i]);
}

DensityProfileModel::DensityProfileModel(const DensityProfileSettings& settings)
    : settings_(settings) {
  const auto& s = settings_;
  for (const double value : {s.min_altitude_m, s.max_altitude_m, s.step_m, s.correlation_length_m,
                             s.sigma_bottom, s.sigma_top, s.floor}) {
    if (!std::isfinite(value)) throw ApiError("density profile settings must be finite");
  }
  if (!(s.min_altitude_m < s.max_altitude_m)) {
    throw ApiError(fmt::format("density profile: min altitude {} m must be below max {} m",
                               s.min_altitude_m, s.max_altitude_m));
  }
  const double span = s.max_altitude_m - s.min_altitude_m;
  if (!(s.step_m > 0.0 && s.step_m <= span)) {
    throw ApiError(fmt::format("density profile: step {} m must lie in (0, {}]", s.step_m, span));
  }
  const double steps = span / s.step_m;
  const double whole = std::round(steps);
  if (std::abs(steps - whole) > 1e-9 * std::max(1.0, whole) || whole > 1e6) {
    throw ApiError(fmt::format(
        "density profile: the span {} m must be a whole number (at most 1e6) of {} m steps", span,
        s.step_m));
  }
  if (!(s.correlation_length_m > 0.0)) {
    throw ApiError("density profile: correlation length must be positive");
  }
  if (!(s.sigma_bottom >= 0.0 && s.sigma_top >= 0.0)) {
    throw ApiError("density profile: sigma must be >= 0");
  }
  if (!(s.floor > 0.0 && s.floor < 1.0)) {
    throw ApiError(fmt::format("density profile: floor {} must lie in (0, 1)", s.floor));
  }
  points_ = static_cast<std::size_t>(whole) + 1;
}

double DensityProfileModel::Sigma(double altitude_m) const {
  const auto& s = settings_;
  const double fraction =
      std::clamp((altitude_m - s.min_altitude_m) / (s.max_altitude_m - s.min_altitude_m), 0.0, 1.0);
  return s.sigma_bottom + fraction * (s.sigma_top - s.sigma_bottom);
}

DensityProfile DensityProfileModel::FromNormals(double bias,
                                                const std::vector<double>& normals) const {
  if (normals.size() != points_) {
    throw ApiError(
        fmt::format("density profile: got {} normals, expected {}", normals.size(), points_));
  }
  if (!std::isfinite(bias)) throw ApiError("density profile: bias must be finite");
  const auto& s = settings_;
  const double step = (s.max_altitude_m - s.min_altitude_m) / static_cast<double>(points_ - 1);
  const double decay = std::exp(-step / s.correlation_length_m);
  // sqrt(1 - decay^2) computed without cancellation for short steps.
  const double innovation = std::sqrt(-std::expm1(-2.0 * step / s.correlation_length_m));
  DensityProfile profile;
  profile.altitude_m.resize(points_);
  profile.multiplier.resize(points_);
  double x = normals[0];
  for (std::size_t i = 0; i < points_; ++i) {
    if (i > 0) x = decay * x + innovation * normals[i];
    const double altitude_m =
        i + 1 == points_ ? s.max_altitude_m : s.min_altitude_m + static_cast<double>(i) * step;
    const double value = 1.0 + bias + Sigma(altitude_m) * x;
    profile.altitude_m[i] = altitude_m;
    if (value < s.floor) {
      profile.multiplier[i] = s.floor;
      ++profile.clipped_points;
    } else {
      profile.multiplier[i] = value;
    }
  }
  return profile;
}

DensityProfile DensityProfileModel::Sample(double bias, std::uint64_t seed,
                                           std::uint64_t trial) const {
  RandomStream stream(seed, trial, stream_purpose::kDensityProfile, 0);
  std::vector<double> normals(points_);
  for (double& z : normals) z = stream.NextNormal();
  return FromNormals(bias, normals);
}

}  // namespace corridor::dispersions
