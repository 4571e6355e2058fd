#pragma once
// 3-DOF entry dynamics over a spherical rotating planet (Wang 2018, Eqs.
// 5.1-5.6), the bank-rate-augmented optimizer model (Eqs. 5.17-5.20) and the
// path constraints (Eqs. 5.12-5.14).
//
// All states here are dimensionless in the seed's scaling (see Scaling):
//   x = [r, theta, phi, V, gamma, psi] (+ sigma for the 7-state model)
// with r the radius over R0, theta longitude, phi latitude (rad), V the
// Earth-relative speed over sqrt(R0 g0), gamma the flight-path angle, psi the
// heading measured clockwise from north and sigma the bank angle (rad).
// Derivatives are with respect to dimensionless time t / sqrt(R0/g0).
//
// EntryModel is immutable after construction and safe to share between
// threads; every method is const and allocation-free.

#include <Eigen/Core>
#include <memory>

#include "core/models/aerodynamics.h"
#include "core/models/atmosphere.h"
#include "core/models/environment.h"
#include "core/models/planet.h"

namespace corridor::models {

enum StateIndex : int { kR = 0, kTheta = 1, kPhi = 2, kV = 3, kGamma = 4, kPsi = 5, kSigma = 6 };

using Vector6 = Eigen::Matrix<double, 6, 1>;
using Vector7 = Eigen::Matrix<double, 7, 1>;
using Matrix7 = Eigen::Matrix<double, 7, 7>;

struct EntryModelConfig {
  Planet planet;
  Vehicle vehicle;
  std::shared_ptr<const AtmosphereModel> atmosphere;  // required
  // Stagnation heat rate Qdot [W/m^2] = kQ rho[kg/m^3]^n V[m/s]^m with kQ the
  // coefficient, n the density and m the speed exponent (the benchmark's
  // kQ = 1.65e-4, n = 0.5, m = 3.15; Sutton-Graves is kQ = k / sqrt(nose
  // radius), n = 0.5, m = 3).
  double heat_rate_coefficient = 1.65e-4;
  double heat_rate_density_exponent = 0.5;
  double heat_rate_speed_exponent = 3.15;
};

// Heat rate, dynamic pressure and normal load, in SI units, with their
// gradients with respect to the dimensionless 7-state (only r and V enter).
struct PathValues {
  double heat_rate_W_m2 = 0.0;
  double dynamic_pressure_Pa = 0.0;
  double normal_load_g = 0.0;
  Vector7 heat_rate_gradient = Vector7::Zero();
  Vector7 dynamic_pressure_gradient = Vector7::Zero();
  Vector7 normal_load_gradient = Vector7::Zero();
};

// Aerodynamic accelerations in units of g0.
struct AeroAccelerations {
  double lift_g = 0.0;
  double drag_g = 0.0;
};

class EntryModel {
 public:
  explicit EntryModel(EntryModelConfig config);

  // This model with its lift and drag accelerations scaled by `lift_scale`
  // and `drag_scale` (both positive): guidance's in-flight estimate of its
  // vehicle (ClosedLoopSettings::aero_estimate_gain). Every method of the
  // copy includes the scales, on top of an environment's multipliers where
  // one is passed; the plant flies the unscaled model.
  EntryModel WithAeroScale(double lift_scale, double drag_scale) const;
  double lift_scale() const { return lift_scale_; }
  double drag_scale() const { return drag_scale_; }

  const EntryModelConfig& config() const { return config_; }
  const Scaling& scaling() const { return scaling_; }

  // Full plant dynamics (Eqs. 5.1-5.6), rotation included, at bank `bank_rad`,
  // flown in the environment `env` (multipliers on density, CL and CD).
  Vector6 PlantDerivatives(const Vector6& x, double bank_rad,
                           const EnvironmentDispersion& env) const;

  // Optimizer model x' = f(x) + B u + f_Omega(x) (Eqs. 5.18-5.20), nominal
  // environment. f excludes the planet-rotation terms; its 7th component is 0
  // (B = e7 carries the bank rate u).
  Vector7 Drift(const Vector7& x) const;
  // The rotation terms f_Omega (Coriolis and centripetal), 7th component 0.
  Vector7 RotationTerms(const Vector7& x) const;
  // A(x) = df/dx, the Jacobian of Drift(). With `include_rotation` the
  // Jacobian of Drift() + RotationTerms() instead (used by tracking guidance).
  Matrix7 Jacobian(const Vector7& x, bool include_rotation = false) const;

  // Path constraint values and gradients at the dimensionless state `x` (only
  // r and V are read) in the environment `env`.
  PathValues Path(const Vector7& x, const EnvironmentDispersion& env = {}) const;
  AeroAccelerations Aero(double radius, double speed, const EnvironmentDispersion& env = {}) const;

 private:
  EntryModelConfig config_;
  Scaling scaling_;
  double lift_drag_factor_;  // R0 Aref / (2 m)
  double lift_scale_ = 1.0;  // see WithAeroScale()
  double drag_scale_ = 1.0;
};

}  // namespace corridor::models
