#pragma once
// The true environment a dispersed trial flies in, as multipliers on the
// nominal models. Guidance never sees it: it plans with nominal models, or
// (online) with its own estimate of the lift and drag from the sensed
// accelerations (EntryModel::WithAeroScale).

#include <vector>

namespace corridor::models {

struct EnvironmentDispersion {
  // Density multiplier profile on geometric altitude: piecewise linear between
  // the grid points, held constant beyond the ends. Both empty means 1. The
  // grid must be strictly increasing and the two vectors of equal length.
  std::vector<double> density_profile_altitude_m;
  std::vector<double> density_profile_multiplier;
  // Constant density multiplier applied on top of the profile (a bias of +5 %
  // is 1.05).
  double density_multiplier = 1.0;
  double lift_multiplier = 1.0;       // on CL
  double drag_multiplier = 1.0;       // on CD
  double heat_rate_multiplier = 1.0;  // on the heat-rate coefficient kQ
  // On the plant's bank actuator time constant (a dispersed vehicle's actuator).
  double actuator_time_constant_multiplier = 1.0;

  // Throws ApiError when the profile is malformed or a multiplier is not positive.
  void Validate() const;
  // Total density multiplier at `altitude_m` (profile times constant bias).
  double DensityMultiplier(double altitude_m) const;
  bool IsNominal() const;
};

}  // namespace corridor::models
