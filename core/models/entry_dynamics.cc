#include "core/models/entry_dynamics.h"

#include <unsupported/Eigen/AutoDiff>

#include <cmath>

#include "core/common/error.h"

namespace corridor::models {
namespace {

using AD = Eigen::AutoDiffScalar<Vector7>;

// Value of a scalar, for double and AutoDiff alike.
double ValueOf(double x) { return x; }
double ValueOf(const AD& x) { return x.value(); }

// f(x) with df/dx = gradient, applied through the chain rule to the argument.
double Chain(double f, double /*gradient*/, double /*argument*/) { return f; }
AD Chain(double f, double gradient, const AD& argument) {
  return AD(f, gradient * argument.derivatives());
}
// f(x, y) with gradients df/dx and df/dy.
double Chain2(double f, double /*gx*/, double /*x*/, double /*gy*/, double /*y*/) { return f; }
AD Chain2(double f, double gx, const AD& x, double gy, const AD& y) {
  return AD(f, gx * x.derivatives() + gy * y.derivatives());
}

// Nominal environment shared by the optimizer-model evaluations.
const EnvironmentDispersion& Nominal() {
  static const EnvironmentDispersion nominal;
  return nominal;
}

struct Forces {
  // Dimensionless lift and drag accelerations (units of g0).
  template <typename T>
  static void Evaluate(const EntryModel& model, double lift_drag_factor, const T& r, const T& v,
                       const EnvironmentDispersion& env, T& lift, T& drag) {
    const Scaling& s = model.scaling();
    const double altitude_m = s.AltitudeFromRadius(ValueOf(r));
    const DensitySample ds = model.config().atmosphere->Evaluate(altitude_m);
    const double mult = env.DensityMultiplier(altitude_m);
    // d(altitude_m)/dr = R0. The profile multiplier's own slope is not
    // differentiated: only the plant uses dispersed environments.
    const T rho =
        Chain(ds.density_kg_m3 * mult, ds.density_gradient_kg_m4 * mult * s.length_m(), r);
    const AeroModel& aero = model.config().vehicle.aero;
    const AeroCoefficients c = aero.Evaluate(
        s.SpeedToSi(ValueOf(v)),
        aero.uses_mach() ? model.config().atmosphere->SpeedOfSound(altitude_m) : SoundSpeed{});
    // d/dr = R0 d/dh; d/dV (dimensionless) = sqrt(R0 g0) d/dV (SI).
    const double lm = env.lift_multiplier * model.lift_scale();
    const double dm = env.drag_multiplier * model.drag_scale();
    const T cl = Chain2(c.lift * lm, c.lift_speed_gradient * lm * s.speed_m_s(), v,
                        c.lift_altitude_gradient * lm * s.length_m(), r);
    const T cd = Chain2(c.drag * dm, c.drag_speed_gradient * dm * s.speed_m_s(), v,
                        c.drag_altitude_gradient * dm * s.length_m(), r);
    const T q = lift_drag_factor * rho * v * v;
    lift = q * cl;
    drag = q * cd;
  }
};

// Eqs. 5.1-5.6 without rotation terms, for any scalar type.
template <typename T>
void DriftTerms(const T& r, const T& phi, const T& v, const T& gamma, const T& psi, const T& sigma,
                const T& lift, const T& drag, T out[6]) {
  using std::cos;
  using std::sin;
  using std::tan;
  const T cg = cos(gamma), sg = sin(gamma);
  const T cpsi = cos(psi), spsi = sin(psi);
  out[kR] = v * sg;
  out[kTheta] = v * cg * spsi / (r * cos(phi));
  out[kPhi] = v * cg * cpsi / r;
  out[kV] = -drag - sg / (r * r);
  out[kGamma] = lift * cos(sigma) / v + (v * v - 1.0 / r) * cg / (v * r);
  out[kPsi] = lift * sin(sigma) / (v * cg) + v * cg * spsi * tan(phi) / r;
}

// The Coriolis and centripetal terms of Eqs. 5.4-5.6.
template <typename T>
void RotationTermsT(double omega, const T& r, const T& phi, const T& v, const T& gamma,
                    const T& psi, T out[6]) {
  using std::cos;
  using std::sin;
  using std::tan;
  const T cg = cos(gamma), sg = sin(gamma);
  const T cpsi = cos(psi), spsi = sin(psi);
  const T cphi = cos(phi), sphi = sin(phi);
  const double w2 = omega * omega;
  out[kR] = T(0.0);
  out[kTheta] = T(0.0);
  out[kPhi] = T(0.0);
  out[kV] = w2 * r * cphi * (sg * cphi - cg * sphi * cpsi);
  out[kGamma] = 2.0 * omega * cphi * spsi + w2 * r * cphi * (cg * cphi + sg * sphi * cpsi) / v;
  out[kPsi] =
      -2.0 * omega * (tan(gamma) * cpsi * cphi - sphi) + w2 * r * sphi * cphi * spsi / (v * cg);
}

}  // namespace

EntryModel::EntryModel(EntryModelConfig config)
    : config_(std::move(config)),
      scaling_(config_.planet),
      lift_drag_factor_(config_.planet.radius_m * config_.vehicle.reference_area_m2 /
                        (2.0 * config_.vehicle.mass_kg)) {
  if (!config_.atmosphere) throw ApiError("EntryModel: an atmosphere model is required");
  if (!(config_.vehicle.mass_kg > 0.0)) throw ApiError("EntryModel: mass_kg must be positive");
  if (!(config_.vehicle.reference_area_m2 > 0.0)) {
    throw ApiError("EntryModel: reference_area_m2 must be positive");
  }
  if (!(config_.heat_rate_coefficient > 0.0)) {
    throw ApiError("EntryModel: heat_rate_coefficient must be positive");
  }
  if (!(config_.heat_rate_density_exponent > 0.0) || !(config_.heat_rate_speed_exponent > 0.0)) {
    throw ApiError("EntryModel: heat-rate exponents must be positive");
  }
}

EntryModel EntryModel::WithAeroScale(double lift_scale, double drag_scale) const {
  if (!(lift_scale > 0.0) || !(drag_scale > 0.0) || !std::isfinite(lift_scale) ||
      !std::isfinite(drag_scale)) {
    throw ApiError("EntryModel::WithAeroScale: the scales must be positive and finite");
  }
  EntryModel scaled = *this;
  scaled.lift_scale_ = lift_scale;
  scaled.drag_scale_ = drag_scale;
  return scaled;
}

AeroAccelerations EntryModel::Aero(double radius, double speed,
                                   const EnvironmentDispersion& env) const {
  AeroAccelerations a;
  Forces::Evaluate(*this, lift_drag_factor_, radius, speed, env, a.lift_g, a.drag_g);
  return a;
}

Vector6 EntryModel::PlantDerivatives(const Vector6& x, double bank_rad,
                                     const EnvironmentDispersion& env) const {
  double lift = 0.0, drag = 0.0;
  Forces::Evaluate(*this, lift_drag_factor_, x[kR], x[kV], env, lift, drag);
  double drift[6], rot[6];
  DriftTerms(x[kR], x[kPhi], x[kV], x[kGamma], x[kPsi], bank_rad, lift, drag, drift);
  RotationTermsT(scaling_.rotation_rate(), x[kR], x[kPhi], x[kV], x[kGamma], x[kPsi], rot);
  Vector6 out;
  for (int i = 0; i < 6; ++i) out[i] = drift[i] + rot[i];
  return out;
}

Vector7 EntryModel::Drift(const Vector7& x) const {
  double lift = 0.0, drag = 0.0;
  Forces::Evaluate(*this, lift_drag_factor_, x[kR], x[kV], Nominal(), lift, drag);
  double drift[6];
  DriftTerms(x[kR], x[kPhi], x[kV], x[kGamma], x[kPsi], x[kSigma], lift, drag, drift);
  Vector7 out;
  for (int i = 0; i < 6; ++i) out[i] = drift[i];
  out[kSigma] = 0.0;
  return out;
}

Vector7 EntryModel::RotationTerms(const Vector7& x) const {
  double rot[6];
  RotationTermsT(scaling_.rotation_rate(), x[kR], x[kPhi], x[kV], x[kGamma], x[kPsi], rot);
  Vector7 out;
  for (int i = 0; i < 6; ++i) out[i] = rot[i];
  out[kSigma] = 0.0;
  return out;
}

Matrix7 EntryModel::Jacobian(const Vector7& x, bool include_rotation) const {
  AD ax[7];
  for (int i = 0; i < 7; ++i) ax[i] = AD(x[i], 7, i);
  AD lift, drag;
  Forces::Evaluate(*this, lift_drag_factor_, ax[kR], ax[kV], Nominal(), lift, drag);
  AD drift[6];
  DriftTerms(ax[kR], ax[kPhi], ax[kV], ax[kGamma], ax[kPsi], ax[kSigma], lift, drag, drift);
  Matrix7 jac = Matrix7::Zero();
  for (int i = 0; i < 6; ++i) jac.row(i) = drift[i].derivatives().transpose();
  if (include_rotation) {
    AD rot[6];
    RotationTermsT(scaling_.rotation_rate(), ax[kR], ax[kPhi], ax[kV], ax[kGamma], ax[kPsi], rot);
    for (int i = 0; i < 6; ++i) {
      if (rot[i].derivatives().size() == 7) jac.row(i) += rot[i].derivatives().transpose();
    }
  }
  return jac;
}

PathValues EntryModel::Path(const Vector7& x, const EnvironmentDispersion& env) const {
  const Scaling& s = scaling_;
  const double altitude_m = s.AltitudeFromRadius(x[kR]);
  const DensitySample ds = config_.atmosphere->Evaluate(altitude_m);
  const double mult = env.DensityMultiplier(altitude_m);
  const double rho = ds.density_kg_m3 * mult;
  const double drho_dr = ds.density_gradient_kg_m4 * mult * s.length_m();
  const double v = s.SpeedToSi(x[kV]);
  const double dv_dV = s.speed_m_s();
  PathValues p;
  // Heat rate kQ rho^n V^m.
  const double kq = config_.heat_rate_coefficient * env.heat_rate_multiplier;
  const double ne = config_.heat_rate_speed_exponent;
  const double nd = config_.heat_rate_density_exponent;
  const double rho_pow = nd == 0.5 ? std::sqrt(rho) : std::pow(rho, nd);
  const double vpow = std::pow(v, ne);
  p.heat_rate_W_m2 = kq * rho_pow * vpow;
  p.heat_rate_gradient[kR] =
      nd == 0.5 ? kq * 0.5 / rho_pow * drho_dr * vpow : kq * nd * rho_pow / rho * drho_dr * vpow;
  p.heat_rate_gradient[kV] = kq * rho_pow * ne * vpow / v * dv_dV;
  // Dynamic pressure.
  p.dynamic_pressure_Pa = 0.5 * rho * v * v;
  p.dynamic_pressure_gradient[kR] = 0.5 * drho_dr * v * v;
  p.dynamic_pressure_gradient[kV] = rho * v * dv_dV;
  // Normal load sqrt(L^2 + D^2) in g.
  const AeroModel& aero = config_.vehicle.aero;
  const AeroCoefficients c = aero.Evaluate(
      v, aero.uses_mach() ? config_.atmosphere->SpeedOfSound(altitude_m) : SoundSpeed{});
  const double lm = env.lift_multiplier * lift_scale_, dm = env.drag_multiplier * drag_scale_;
  const double cl = c.lift * lm, cd = c.drag * dm;
  const double dcl = c.lift_speed_gradient * lm;
  const double dcd = c.drag_speed_gradient * dm;
  const double dcl_dh = c.lift_altitude_gradient * lm;
  const double dcd_dh = c.drag_altitude_gradient * dm;
  const double cr = std::sqrt(cl * cl + cd * cd);
  const double k =
      config_.vehicle.reference_area_m2 / (config_.vehicle.mass_kg * s.acceleration_m_s2());
  p.normal_load_g = k * p.dynamic_pressure_Pa * cr;
  p.normal_load_gradient[kR] =
      k * p.dynamic_pressure_gradient[kR] * cr +
      k * p.dynamic_pressure_Pa * (cl * dcl_dh + cd * dcd_dh) / cr * s.length_m();
  p.normal_load_gradient[kV] = k * (p.dynamic_pressure_gradient[kV] * cr +
                                    p.dynamic_pressure_Pa * (cl * dcl + cd * dcd) / cr * dv_dV);
  return p;
}

}  // namespace corridor::models
