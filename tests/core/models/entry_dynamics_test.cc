// Tests of core/models/entry_dynamics.cc: the Jacobian and path-constraint
// gradients against central finite differences, and the spherical equations
// of motion against an independent Cartesian formulation.
#include "core/models/entry_dynamics.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <memory>
#include <random>
#include <vector>

namespace corridor::models {
namespace {

EntryModel MakeModel() {
  EntryModelConfig config;
  config.atmosphere = MakeUs76Atmosphere();
  return EntryModel(config);
}

// A random state inside the flight envelope: 20-110 km, 400-7600 m/s, flight
// path -30..+5 deg, any heading, latitude within +-80 deg, bank within +-80 deg.
Vector7 RandomState(const Scaling& s, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Vector7 x;
  x[kR] = s.RadiusFromAltitude(20e3 + 90e3 * u(rng));
  x[kTheta] = (-60.0 + 120.0 * u(rng)) * kDegToRad;
  x[kPhi] = (-80.0 + 160.0 * u(rng)) * kDegToRad;
  x[kV] = s.SpeedToScaled(400.0 + 7200.0 * u(rng));
  x[kGamma] = (-30.0 + 35.0 * u(rng)) * kDegToRad;
  x[kPsi] = (-180.0 + 360.0 * u(rng)) * kDegToRad;
  x[kSigma] = (-80.0 + 160.0 * u(rng)) * kDegToRad;
  return x;
}

// Central differences with a step relative to each state's scale.
Matrix7 FiniteDifferenceJacobian(const EntryModel& model, const Vector7& x, bool rotation) {
  Matrix7 jac;
  const Vector7 steps = (Vector7() << 1e-7, 1e-6, 1e-6, 1e-6, 1e-6, 1e-6, 1e-6).finished();
  for (int j = 0; j < 7; ++j) {
    Vector7 xp = x, xm = x;
    xp[j] += steps[j];
    xm[j] -= steps[j];
    Vector7 fp = model.Drift(xp), fm = model.Drift(xm);
    if (rotation) {
      fp += model.RotationTerms(xp);
      fm += model.RotationTerms(xm);
    }
    jac.col(j) = (fp - fm) / (2.0 * steps[j]);
  }
  return jac;
}

TEST(EntryModel, JacobianMatchesFiniteDifferences) {
  const EntryModel model = MakeModel();
  std::mt19937_64 rng(20180501);
  double worst = 0.0;
  for (int trial = 0; trial < 400; ++trial) {
    const Vector7 x = RandomState(model.scaling(), rng);
    // The speed schedule of alpha has a kink at 4570 m/s: skip states too close.
    if (std::abs(model.scaling().SpeedToSi(x[kV]) - 4570.0) < 1.0) continue;
    for (bool rotation : {false, true}) {
      const Matrix7 analytic = model.Jacobian(x, rotation);
      const Matrix7 fd = FiniteDifferenceJacobian(model, x, rotation);
      const double scale = std::max(1.0, fd.cwiseAbs().maxCoeff());
      for (int i = 0; i < 7; ++i) {
        for (int j = 0; j < 7; ++j) {
          const double err =
              std::abs(analytic(i, j) - fd(i, j)) / std::max(std::abs(fd(i, j)), 1e-3 * scale);
          worst = std::max(worst, err);
          EXPECT_LT(err, 1e-6) << "entry (" << i << "," << j << ") trial " << trial;
        }
      }
    }
  }
  RecordProperty("worst_relative_error", std::to_string(worst));
}

TEST(EntryModel, PathGradientsMatchFiniteDifferences) {
  const EntryModel model = MakeModel();
  std::mt19937_64 rng(7);
  EnvironmentDispersion env;
  env.density_multiplier = 1.04;
  env.lift_multiplier = 0.97;
  env.drag_multiplier = 1.02;
  for (int trial = 0; trial < 300; ++trial) {
    const Vector7 x = RandomState(model.scaling(), rng);
    if (std::abs(model.scaling().SpeedToSi(x[kV]) - 4570.0) < 1.0) continue;
    const PathValues p = model.Path(x, env);
    for (int j : {static_cast<int>(kR), static_cast<int>(kV)}) {
      const double h = j == kR ? 1e-8 : 1e-6;
      Vector7 xp = x, xm = x;
      xp[j] += h;
      xm[j] -= h;
      const PathValues pp = model.Path(xp, env), pm = model.Path(xm, env);
      EXPECT_NEAR(p.heat_rate_gradient[j], (pp.heat_rate_W_m2 - pm.heat_rate_W_m2) / (2 * h),
                  1e-6 * std::abs(p.heat_rate_gradient[j]) + 1e-9);
      EXPECT_NEAR(p.dynamic_pressure_gradient[j],
                  (pp.dynamic_pressure_Pa - pm.dynamic_pressure_Pa) / (2 * h),
                  1e-6 * std::abs(p.dynamic_pressure_gradient[j]) + 1e-9);
      EXPECT_NEAR(p.normal_load_gradient[j], (pp.normal_load_g - pm.normal_load_g) / (2 * h),
                  1e-6 * std::abs(p.normal_load_gradient[j]) + 1e-12);
    }
  }
}

// A table vehicle (CL, CD nonlinear in Mach and alpha, alpha scheduled in
// Mach) in US76, whose speed of sound varies with altitude, with a general
// power-law heat rate.
EntryModel MakeTableModel() {
  std::vector<double> mach = {0.5, 2.0, 4.0, 8.0, 12.0, 18.0, 25.0, 35.0};
  std::vector<double> alpha = {0.0, 6.0, 12.0, 18.0, 24.0, 30.0, 45.0};
  std::vector<double> cl, cd;
  for (double m : mach) {
    for (double a : alpha) {
      cl.push_back(0.03 * a + 0.4 / m + 2e-4 * a * a);
      cd.push_back(0.04 + 0.001 * a * a / (1.0 + 0.1 * m));
    }
  }
  AeroTables t;
  t.schedule_axis = AeroTables::ScheduleAxis::kMach;
  t.alpha_schedule =
      std::make_shared<LinearTable1D>(std::vector<double>{1.0, 5.0, 10.0, 20.0, 30.0},
                                      std::vector<double>{6.0, 10.0, 15.0, 25.0, 30.0});
  t.lift = std::make_shared<BilinearTable2D>(mach, alpha, cl);
  t.drag = std::make_shared<BilinearTable2D>(mach, alpha, cd);
  t.lift_scale = 1.05;
  EntryModelConfig config;
  config.vehicle.aero = AeroModel(t);
  config.vehicle.mass_kg = 900.0;
  config.vehicle.reference_area_m2 = 0.48;
  config.atmosphere = MakeUs76Atmosphere();
  config.heat_rate_coefficient = 1.2e-4;
  config.heat_rate_density_exponent = 0.8;
  config.heat_rate_speed_exponent = 3.0;
  return EntryModel(config);
}

TEST(EntryModel, TableVehicleJacobianAndPathGradientsMatchFiniteDifferences) {
  const EntryModel model = MakeTableModel();
  std::mt19937_64 rng(15);
  EnvironmentDispersion env;
  env.heat_rate_multiplier = 1.1;
  env.lift_multiplier = 0.95;
  const Vector7 steps = (Vector7() << 1e-8, 1e-6, 1e-6, 1e-6, 1e-6, 1e-6, 1e-6).finished();
  int checked = 0;
  for (int trial = 0; trial < 300; ++trial) {
    Vector7 x = RandomState(model.scaling(), rng);
    // Below 86 km, where the speed of sound (hence Mach) varies with altitude.
    x[kR] = model.scaling().RadiusFromAltitude(20e3 + 60e3 * (x[kR] - 1.0) / (110e3 / 6378e3));
    const Matrix7 analytic = model.Jacobian(x, true);
    const PathValues p = model.Path(x, env);
    for (int j = 0; j < 7; ++j) {
      Vector7 xp = x, xm = x;
      xp[j] += steps[j];
      xm[j] -= steps[j];
      // The interpolants' derivatives jump on grid lines (and the speed of
      // sound's at US76 layer bases): skip a column whose step crosses one.
      // Smooth, the two one-sided changes of the Jacobian agree to second
      // order; across a kink only one of them carries the jump.
      const Vector7 up = model.Jacobian(xp, true).col(j) - analytic.col(j);
      const Vector7 down = analytic.col(j) - model.Jacobian(xm, true).col(j);
      if ((up - down).norm() > 1e-7 * std::max(1.0, analytic.col(j).norm())) continue;
      const Vector7 fd =
          (model.Drift(xp) + model.RotationTerms(xp) - model.Drift(xm) - model.RotationTerms(xm)) /
          (2.0 * steps[j]);
      for (int i = 0; i < 7; ++i) {
        EXPECT_NEAR(analytic(i, j), fd[i], 1e-6 * std::max(1.0, std::abs(fd[i])))
            << "entry (" << i << "," << j << ") trial " << trial;
      }
      if (j == kR || j == kV) {
        const PathValues pp = model.Path(xp, env), pm = model.Path(xm, env);
        EXPECT_NEAR(p.heat_rate_gradient[j],
                    (pp.heat_rate_W_m2 - pm.heat_rate_W_m2) / (2 * steps[j]),
                    1e-5 * std::abs(p.heat_rate_gradient[j]) + 1e-9);
        EXPECT_NEAR(p.normal_load_gradient[j],
                    (pp.normal_load_g - pm.normal_load_g) / (2 * steps[j]),
                    1e-5 * std::abs(p.normal_load_gradient[j]) + 1e-9);
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 1500);
}

TEST(EntryModel, PowerLawHeatRateFromDefinition) {
  const EntryModel model = MakeTableModel();
  const Scaling& s = model.scaling();
  Vector7 x = Vector7::Zero();
  x[kR] = s.RadiusFromAltitude(50e3);
  x[kV] = s.SpeedToScaled(5000.0);
  EnvironmentDispersion env;
  env.heat_rate_multiplier = 1.1;
  const double rho = MakeUs76Atmosphere()->Density(50e3);
  EXPECT_NEAR(model.Path(x, env).heat_rate_W_m2 /
                  (1.1 * 1.2e-4 * std::pow(rho, 0.8) * std::pow(5000.0, 3.0)),
              1.0, 1e-12);
}

TEST(EntryModel, PathValuesFromDefinitions) {
  const EntryModel model = MakeModel();
  const Scaling& s = model.scaling();
  Vector7 x = Vector7::Zero();
  x[kR] = s.RadiusFromAltitude(50000.0);
  x[kV] = s.SpeedToScaled(5000.0);
  const PathValues p = model.Path(x);
  const double rho = Us76Atmosphere().Density(50000.0);
  EXPECT_NEAR(p.heat_rate_W_m2 / (1.65e-4 * std::sqrt(rho) * std::pow(5000.0, 3.15)), 1.0, 1e-10);
  EXPECT_NEAR(p.dynamic_pressure_Pa / (0.5 * rho * 5000.0 * 5000.0), 1.0, 1e-10);
  const AeroCoefficients c = AeroModel().Evaluate(5000.0);
  EXPECT_NEAR(p.normal_load_g,
              p.dynamic_pressure_Pa * 391.22 * std::hypot(c.lift, c.drag) / (104305.0 * 9.81),
              1e-10);
}

// Independent reference: Newton's law in the planet-fixed Cartesian frame,
// a = g + (L + D)/m - 2 w x v - w x (w x r), mapped to the spherical state by
// differentiating the coordinate map numerically.
Eigen::Matrix<double, 6, 1> SphericalFromCartesian(const Eigen::Vector3d& pos,
                                                   const Eigen::Vector3d& vel) {
  const double r = pos.norm();
  const double theta = std::atan2(pos.y(), pos.x());
  const double phi = std::asin(pos.z() / r);
  const Eigen::Vector3d east(-std::sin(theta), std::cos(theta), 0.0);
  const Eigen::Vector3d north(-std::sin(phi) * std::cos(theta), -std::sin(phi) * std::sin(theta),
                              std::cos(phi));
  const Eigen::Vector3d up = pos / r;
  const double ve = vel.dot(east), vn = vel.dot(north), vu = vel.dot(up);
  const double v = vel.norm();
  Eigen::Matrix<double, 6, 1> out;
  out << r, theta, phi, v, std::asin(vu / v), std::atan2(ve, vn);
  return out;
}

TEST(EntryModel, PlantDerivativesMatchCartesianNewtonLaw) {
  const EntryModel model = MakeModel();
  const Scaling& s = model.scaling();
  const double omega = s.rotation_rate();
  std::mt19937_64 rng(42);
  EnvironmentDispersion env;
  env.density_multiplier = 0.96;
  for (int trial = 0; trial < 100; ++trial) {
    const Vector7 x7 = RandomState(s, rng);
    const double r = x7[kR], th = x7[kTheta], ph = x7[kPhi], v = x7[kV], ga = x7[kGamma],
                 ps = x7[kPsi], sigma = x7[kSigma];
    const Eigen::Vector3d up(std::cos(ph) * std::cos(th), std::cos(ph) * std::sin(th),
                             std::sin(ph));
    const Eigen::Vector3d east(-std::sin(th), std::cos(th), 0.0);
    const Eigen::Vector3d north = up.cross(east);
    const Eigen::Vector3d pos = r * up;
    const Eigen::Vector3d vel = v * (std::cos(ga) * std::sin(ps) * east +
                                     std::cos(ga) * std::cos(ps) * north + std::sin(ga) * up);
    const Eigen::Vector3d vhat = vel.normalized();
    const Eigen::Vector3d lift_up = (up - up.dot(vhat) * vhat).normalized();
    const Eigen::Vector3d lift_dir =
        std::cos(sigma) * lift_up + std::sin(sigma) * vhat.cross(lift_up);
    const AeroAccelerations aero = model.Aero(r, v, env);
    const Eigen::Vector3d w(0.0, 0.0, omega);
    const Eigen::Vector3d acc = -pos / (r * r * r) + aero.lift_g * lift_dir - aero.drag_g * vhat -
                                2.0 * w.cross(vel) - w.cross(w.cross(pos));
    // d/dt of the spherical state = (d map / d(pos, vel)) * (vel, acc).
    const double h = 1e-7;
    const Eigen::Matrix<double, 6, 1> plus = SphericalFromCartesian(pos + h * vel, vel + h * acc);
    const Eigen::Matrix<double, 6, 1> minus = SphericalFromCartesian(pos - h * vel, vel - h * acc);
    Eigen::Matrix<double, 6, 1> reference = (plus - minus) / (2.0 * h);
    Vector6 x6 = x7.head<6>();
    const Vector6 rates = model.PlantDerivatives(x6, sigma, env);
    for (int i = 0; i < 6; ++i) {
      EXPECT_NEAR(rates[i], reference[i], 1e-6 * std::max(1.0, std::abs(reference[i])))
          << "component " << i << " trial " << trial;
    }
  }
}

TEST(EntryModel, DriftPlusRotationEqualsPlant) {
  const EntryModel model = MakeModel();
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    const Vector7 x = RandomState(model.scaling(), rng);
    const Vector7 sum = model.Drift(x) + model.RotationTerms(x);
    const Vector6 plant = model.PlantDerivatives(x.head<6>(), x[kSigma], {});
    EXPECT_LT((sum.head<6>() - plant).norm(), 1e-14);
    EXPECT_EQ(sum[kSigma], 0.0);
  }
}

// A model with its lift and drag scaled (guidance's in-flight estimate) is
// the unscaled model flown in an environment with those coefficient
// multipliers: the same accelerations, derivatives and normal load. Density
// is not scaled, so the heat rate and dynamic pressure stay the unscaled
// model's. A scaled model's Jacobian is still its drift's derivative.
TEST(EntryModel, AeroScaleActsAsCoefficientMultipliers) {
  const EntryModel model = MakeModel();
  const EntryModel scaled = model.WithAeroScale(0.9025, 1.1025);
  EXPECT_EQ(scaled.lift_scale(), 0.9025);
  EXPECT_EQ(scaled.drag_scale(), 1.1025);
  EnvironmentDispersion env;
  env.lift_multiplier = 0.9025;
  env.drag_multiplier = 1.1025;
  EnvironmentDispersion extra;  // on top of the scales
  extra.lift_multiplier = 1.04;
  extra.drag_multiplier = 0.97;
  EnvironmentDispersion both;
  both.lift_multiplier = 0.9025 * 1.04;
  both.drag_multiplier = 1.1025 * 0.97;
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 50; ++trial) {
    const Vector7 x = RandomState(model.scaling(), rng);
    const Vector6 expected = model.PlantDerivatives(x.head<6>(), x[kSigma], env);
    const Vector7 sum = scaled.Drift(x) + scaled.RotationTerms(x);
    EXPECT_LT((sum.head<6>() - expected).norm(), 1e-14 * (1.0 + expected.norm()));
    EXPECT_LT((scaled.PlantDerivatives(x.head<6>(), x[kSigma], {}) - expected).norm(),
              1e-14 * (1.0 + expected.norm()));
    const Vector6 composed = model.PlantDerivatives(x.head<6>(), x[kSigma], both);
    EXPECT_LT((scaled.PlantDerivatives(x.head<6>(), x[kSigma], extra) - composed).norm(),
              1e-13 * (1.0 + composed.norm()));
    const AeroAccelerations a = scaled.Aero(x[kR], x[kV]);
    const AeroAccelerations b = model.Aero(x[kR], x[kV]);
    EXPECT_NEAR(a.lift_g, 0.9025 * b.lift_g, 1e-14 * b.lift_g);
    EXPECT_NEAR(a.drag_g, 1.1025 * b.drag_g, 1e-14 * b.drag_g);
    const PathValues p = scaled.Path(x);
    const PathValues q = model.Path(x, env);
    const PathValues nominal = model.Path(x);
    EXPECT_DOUBLE_EQ(p.normal_load_g, q.normal_load_g);
    EXPECT_DOUBLE_EQ(p.normal_load_gradient[kR], q.normal_load_gradient[kR]);
    EXPECT_EQ(p.heat_rate_W_m2, nominal.heat_rate_W_m2);
    EXPECT_EQ(p.dynamic_pressure_Pa, nominal.dynamic_pressure_Pa);
    if (std::abs(model.scaling().SpeedToSi(x[kV]) - 4570.0) < 1.0) continue;
    const Matrix7 analytic = scaled.Jacobian(x, true);
    const Matrix7 fd = FiniteDifferenceJacobian(scaled, x, true);
    const double scale = std::max(1.0, fd.cwiseAbs().maxCoeff());
    EXPECT_LT((analytic - fd).cwiseAbs().maxCoeff(), 1e-6 * scale) << trial;
  }
  EXPECT_THROW(model.WithAeroScale(0.0, 1.0), std::exception);
  EXPECT_THROW(model.WithAeroScale(1.0, std::nan("")), std::exception);
}

}  // namespace
}  // namespace corridor::models
