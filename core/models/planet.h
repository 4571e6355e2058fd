#pragma once
// Planet constants and the nondimensional scaling used by the optimizer.
//
// Entry dynamics are written in the seed's scaling (Wang 2018, chapter 5):
// lengths by the planet radius R0, speeds by sqrt(R0 g0), time by sqrt(R0/g0)
// and accelerations by g0. Gravity is inverse-square, g = g0 (R0/r)^2, so the
// dimensionless gravitational acceleration is 1/r^2.

#include <cmath>

namespace corridor::models {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDegToRad = kPi / 180.0;
inline constexpr double kRadToDeg = 180.0 / kPi;

// A spherical, uniformly rotating planet.
struct Planet {
  double radius_m = 6378.0e3;                 // R0: reference radius, also the altitude datum
  double gravity_m_s2 = 9.81;                 // g0: gravitational acceleration at R0
  double rotation_rate_rad_s = 7.2921159e-5;  // Omega: sidereal rotation rate

  // Validates the constants; throws ApiError when one is not positive (rotation may be zero).
  void Validate() const;
};

// Conversions between SI units and the optimizer's dimensionless variables.
class Scaling {
 public:
  explicit Scaling(const Planet& planet);

  double length_m() const { return length_m_; }        // R0
  double speed_m_s() const { return speed_m_s_; }      // sqrt(R0 g0)
  double time_s() const { return time_s_; }            // sqrt(R0 / g0)
  double acceleration_m_s2() const { return accel_; }  // g0
  // Dimensionless planet rotation rate Omega sqrt(R0/g0).
  double rotation_rate() const { return rotation_; }

  double RadiusFromAltitude(double altitude_m) const {
    return (length_m_ + altitude_m) / length_m_;
  }
  double AltitudeFromRadius(double radius) const { return radius * length_m_ - length_m_; }
  double SpeedToScaled(double speed_m_s) const { return speed_m_s / speed_m_s_; }
  double SpeedToSi(double speed) const { return speed * speed_m_s_; }
  double TimeToScaled(double time_s) const { return time_s / time_s_; }
  double TimeToSi(double time) const { return time * time_s_; }

 private:
  double length_m_;
  double speed_m_s_;
  double time_s_;
  double accel_;
  double rotation_;
};

}  // namespace corridor::models
