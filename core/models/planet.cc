#include "core/models/planet.h"

#include "core/common/error.h"

namespace corridor::models {

void Planet::Validate() const {
  if (!(radius_m > 0.0)) throw ApiError("Planet: radius_m must be positive");
  if (!(gravity_m_s2 > 0.0)) throw ApiError("Planet: gravity_m_s2 must be positive");
  if (!std::isfinite(rotation_rate_rad_s))
    throw ApiError("Planet: rotation_rate_rad_s must be finite");
}

Scaling::Scaling(const Planet& planet)
    : length_m_(planet.radius_m),
      speed_m_s_(std::sqrt(planet.radius_m * planet.gravity_m_s2)),
      time_s_(std::sqrt(planet.radius_m / planet.gravity_m_s2)),
      accel_(planet.gravity_m_s2),
      rotation_(planet.rotation_rate_rad_s * std::sqrt(planet.radius_m / planet.gravity_m_s2)) {
  planet.Validate();
}

}  // namespace corridor::models
