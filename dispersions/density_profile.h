#pragma once
// Altitude-correlated random density perturbations.
//
// A density profile multiplies the nominal atmosphere's density:
//
//   multiplier(h) = max(floor, 1 + bias + sigma(h) X(h))
//
// where X is a first-order Gauss-Markov process in altitude with unit
// variance and correlation length L (corr(X(h1), X(h2)) = exp(-|h1 - h2| / L)),
// the construction used by GRAM-style atmosphere dispersions in EDL analysis.
// X is drawn on a uniform altitude grid h_i = h_min + i dh with the exact
// discretization
//
//   X_0 ~ N(0, 1),   X_{i+1} = exp(-dh / L) X_i + sqrt(1 - exp(-2 dh / L)) w_i,
//
// w_i independent standard normals, so the grid values have exactly the
// continuous process's joint distribution. sigma(h) varies linearly from
// sigma_bottom at h_min to sigma_top at h_max (equal for a constant sigma).
// The multiplier is clipped below at `floor` (> 0) so that the plant never
// sees a non-positive density; the number of clipped grid points is reported
// with each profile. Between grid points the multiplier is interpolated
// linearly, and outside the grid it is held at the end values.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace corridor::dispersions {

// One drawn profile, as plain vectors the plant can interpolate.
struct DensityProfile {
  std::vector<double> altitude_m;  // increasing, uniformly spaced
  std::vector<double> multiplier;  // same length; every entry >= the model's floor
  std::size_t clipped_points = 0;  // grid points raised to the floor

  // Linear interpolation of the multiplier, held constant beyond the grid.
  // Returns 1 for an empty profile.
  double MultiplierAt(double query_altitude_m) const;
};

struct DensityProfileSettings {
  double min_altitude_m = 0.0;
  double max_altitude_m = 130000.0;
  double step_m = 1000.0;
  double correlation_length_m = 10000.0;
  double sigma_bottom = 0.0;  // fraction (0.05 = 5 %) at min_altitude_m
  double sigma_top = 0.0;     // fraction at max_altitude_m
  double floor = 0.05;        // lowest multiplier, in (0, 1)
};

class DensityProfileModel {
 public:
  // Throws ApiError unless min < max, 0 < step <= max - min, (max - min) is a
  // whole number of steps (within 1e-9 of a step), the grid has at most
  // 1,000,001 points, correlation length > 0, both sigmas >= 0, and
  // 0 < floor < 1.
  explicit DensityProfileModel(const DensityProfileSettings& settings);

  const DensityProfileSettings& settings() const { return settings_; }
  std::size_t grid_points() const { return points_; }
  double Sigma(double altitude_m) const;

  // The profile for a given bias (a fraction) and the grid's standard
  // normals: X_0 = normals[0], w_i = normals[i + 1]. `normals` must have
  // grid_points() entries (ApiError otherwise).
  DensityProfile FromNormals(double bias, const std::vector<double>& normals) const;
  // The profile of a trial: the normals are the first grid_points() normals
  // of the stream (seed, trial, stream_purpose::kDensityProfile, 0).
  DensityProfile Sample(double bias, std::uint64_t seed, std::uint64_t trial) const;

 private:
  DensityProfileSettings settings_;
  std::size_t points_ = 0;
};

}  // namespace corridor::dispersions
