#include "core/models/atmosphere.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/common/error.h"

namespace corridor::models {
namespace {

// U.S. Standard Atmosphere 1976 constants.
constexpr double kEarthRadiusUs76_m = 6356766.0;           // r0 for geopotential altitude
constexpr double kG0 = 9.80665;                            // m/s^2
constexpr double kGasConstant = 8.31432;                   // R*, J/(mol K) (the standard's value)
constexpr double kMolarMass0 = 28.9644e-3;                 // M0, kg/mol
constexpr double kGmr = kG0 * kMolarMass0 / kGasConstant;  // K/m

struct Layer {
  double base_geopotential_m;
  double lapse_K_m;
};
constexpr std::array<Layer, 7> kLayers{{{0.0, -6.5e-3},
                                        {11000.0, 0.0},
                                        {20000.0, 1.0e-3},
                                        {32000.0, 2.8e-3},
                                        {47000.0, 0.0},
                                        {51000.0, -2.8e-3},
                                        {71000.0, -2.0e-3}}};
constexpr double kTopGeopotential_m = 84852.0;
constexpr double kUpperStart_m = 86000.0;

struct LayerBase {
  double temperature_K;
  double pressure_Pa;
};

// Temperature and pressure at every layer base, integrated once.
const std::array<LayerBase, 7>& LayerBases() {
  static const std::array<LayerBase, 7> bases = [] {
    std::array<LayerBase, 7> b{};
    b[0] = {288.15, 101325.0};
    for (std::size_t i = 1; i < kLayers.size(); ++i) {
      const double dh = kLayers[i].base_geopotential_m - kLayers[i - 1].base_geopotential_m;
      const double lapse = kLayers[i - 1].lapse_K_m;
      const double t0 = b[i - 1].temperature_K;
      const double t1 = t0 + lapse * dh;
      const double p1 = lapse == 0.0 ? b[i - 1].pressure_Pa * std::exp(-kGmr * dh / t0)
                                     : b[i - 1].pressure_Pa * std::pow(t0 / t1, kGmr / lapse);
      b[i] = {t1, p1};
    }
    return b;
  }();
  return bases;
}

double Geopotential(double z_m) { return kEarthRadiusUs76_m * z_m / (kEarthRadiusUs76_m + z_m); }

std::size_t LayerIndex(double h_geopotential_m) {
  std::size_t i = 0;
  while (i + 1 < kLayers.size() && h_geopotential_m >= kLayers[i + 1].base_geopotential_m) ++i;
  return i;
}

// Published U.S. Standard Atmosphere 1976 densities (Table I, geometric altitude)
// used as spline knots above 86 km. The 86 km value is the lower model's own.
constexpr std::array<double, 8> kUpperKnots_m{90e3, 95e3, 100e3, 110e3, 115e3, 120e3, 130e3, 150e3};
constexpr std::array<double, 8> kUpperDensities{3.416e-6, 1.393e-6, 5.604e-7, 9.708e-8,
                                                4.289e-8, 2.222e-8, 8.152e-9, 2.076e-9};

}  // namespace

static void CheckGas(const GasProperties& gas) {
  if (!(gas.gas_constant_J_kg_K > 0.0) || !(gas.heat_capacity_ratio > 1.0)) {
    throw ApiError("atmosphere: the gas constant must be positive and gamma above 1");
  }
}

ExponentialAtmosphere::ExponentialAtmosphere(double density0_kg_m3, double scale_height_m,
                                             double temperature_K, GasProperties gas)
    : density0_kg_m3_(density0_kg_m3), scale_height_m_(scale_height_m) {
  if (!(density0_kg_m3 > 0.0)) throw ApiError("ExponentialAtmosphere: density0 must be positive");
  if (!(scale_height_m > 0.0))
    throw ApiError("ExponentialAtmosphere: scale height must be positive");
  if (!(temperature_K > 0.0)) throw ApiError("ExponentialAtmosphere: temperature must be positive");
  CheckGas(gas);
  sound_speed_m_s_ = std::sqrt(gas.heat_capacity_ratio * gas.gas_constant_J_kg_K * temperature_K);
}

SoundSpeed ExponentialAtmosphere::SpeedOfSound(double /*altitude_m*/) const {
  return {sound_speed_m_s_, 0.0};
}

TableAtmosphere::TableAtmosphere(std::vector<double> altitude_m, std::vector<double> density_kg_m3,
                                 std::vector<double> temperature_K, GasProperties gas,
                                 std::string source)
    : z_m_(std::move(altitude_m)), gas_(gas), source_(std::move(source)) {
  CheckGas(gas_);
  if (density_kg_m3.size() != z_m_.size() || temperature_K.size() != z_m_.size()) {
    throw ApiError("TableAtmosphere: columns differ in length");
  }
  for (std::size_t i = 0; i < z_m_.size(); ++i) {
    if (!(density_kg_m3[i] > 0.0) || !(temperature_K[i] > 0.0)) {
      throw ApiError("TableAtmosphere: densities and temperatures must be positive");
    }
    ln_rho_.push_back(std::log(density_kg_m3[i]));
  }
  temperature_ = LinearTable1D(z_m_, std::move(temperature_K));  // checks the altitudes
}

DensitySample TableAtmosphere::Evaluate(double altitude_m) const {
  const std::vector<double>& z = z_m_;
  const std::size_t n = z.size();
  std::size_t k = 0;
  if (altitude_m >= z[n - 1]) {
    k = n - 2;
  } else if (altitude_m > z[0]) {
    k = static_cast<std::size_t>(std::upper_bound(z.begin(), z.end(), altitude_m) - z.begin()) - 1;
  }
  const double slope = (ln_rho_[k + 1] - ln_rho_[k]) / (z[k + 1] - z[k]);
  const double rho = std::exp(ln_rho_[k] + slope * (altitude_m - z[k]));
  return {rho, rho * slope};
}

SoundSpeed TableAtmosphere::SpeedOfSound(double altitude_m) const {
  const Sample1D t = temperature_.Evaluate(altitude_m);
  const double c = gas_.heat_capacity_ratio * gas_.gas_constant_J_kg_K;
  const double a = std::sqrt(c * t.value);
  return {a, c * t.slope / (2.0 * a)};
}

std::shared_ptr<const AtmosphereModel> LoadTableAtmosphere(const std::string& path,
                                                           GasProperties gas) {
  return TableAtmosphereOf(ReadCsvTable(path), gas);
}

std::shared_ptr<const AtmosphereModel> TableAtmosphereOf(const CsvTable& t, GasProperties gas) {
  const std::string& path = t.source;
  const char* names[3] = {"altitude_m", "density_kg_m3", "temperature_K"};
  if (t.header.size() != 3) {
    throw InputError(path, 0, "", "expected the columns altitude_m, density_kg_m3, temperature_K");
  }
  std::vector<double> cols[3];
  for (int c = 0; c < 3; ++c) {
    const int j = t.Column(names[c]);
    if (j < 0) {
      throw InputError(path, 0, "",
                       fmt::format("no column '{}'; expected the columns altitude_m, "
                                   "density_kg_m3, temperature_K",
                                   names[c]));
    }
    for (std::size_t i = 0; i < t.rows.size(); ++i) {
      const double v = t.rows[i][static_cast<std::size_t>(j)];
      if (c > 0 && !(v > 0.0)) {
        throw InputError(path, t.lines[i], fmt::format("column {} '{}'", j + 1, names[c]),
                         fmt::format("{:g} is not positive", v));
      }
      cols[c].push_back(v);
    }
    if (c == 0) ExpectIncreasing(t, cols[0], t.lines, fmt::format("column {} 'altitude_m'", j + 1));
  }
  return std::make_shared<TableAtmosphere>(std::move(cols[0]), std::move(cols[1]),
                                           std::move(cols[2]), gas, path);
}

DensitySample ExponentialAtmosphere::Evaluate(double altitude_m) const {
  const double rho = density0_kg_m3_ * std::exp(-altitude_m / scale_height_m_);
  return {rho, -rho / scale_height_m_};
}

std::string ExponentialAtmosphere::Describe() const {
  return fmt::format("exponential(rho0={:g} kg/m^3, hs={:g} m)", density0_kg_m3_, scale_height_m_);
}

SoundSpeed Us76Atmosphere::SpeedOfSound(double altitude_m) const {
  // a = sqrt(gamma R* T_M / M0) with the molecular-scale temperature T_M.
  constexpr double kGamma = 1.4;
  const double z = std::min(altitude_m, kUpperStart_m);
  const double h = Geopotential(z);
  const std::size_t i = LayerIndex(h);
  const double t =
      LayerBases()[i].temperature_K + kLayers[i].lapse_K_m * (h - kLayers[i].base_geopotential_m);
  const double a = std::sqrt(kGamma * kGasConstant * t / kMolarMass0);
  if (altitude_m >= kUpperStart_m) return {a, 0.0};
  const double ratio = kEarthRadiusUs76_m / (kEarthRadiusUs76_m + z);
  return {a, a / (2.0 * t) * kLayers[i].lapse_K_m * ratio * ratio};
}

double Us76Atmosphere::LowerTemperatureK(double altitude_m) {
  const double h = Geopotential(altitude_m);
  const std::size_t i = LayerIndex(h);
  return LayerBases()[i].temperature_K +
         kLayers[i].lapse_K_m * (h - kLayers[i].base_geopotential_m);
}

DensitySample Us76Atmosphere::EvaluateLower(double altitude_m) const {
  const double h = Geopotential(altitude_m);
  const std::size_t i = LayerIndex(h);
  const Layer& layer = kLayers[i];
  const LayerBase& base = LayerBases()[i];
  const double dh = h - layer.base_geopotential_m;
  const double t = base.temperature_K + layer.lapse_K_m * dh;
  const double p =
      layer.lapse_K_m == 0.0
          ? base.pressure_Pa * std::exp(-kGmr * dh / base.temperature_K)
          : base.pressure_Pa * std::pow(base.temperature_K / t, kGmr / layer.lapse_K_m);
  const double rho = p * kMolarMass0 / (kGasConstant * t);
  // d ln(rho)/dH = -(g0 M0 / R* + L) / T ; dH/dz = (r0 / (r0 + z))^2.
  const double dlnrho_dH = -(kGmr + layer.lapse_K_m) / t;
  const double ratio = kEarthRadiusUs76_m / (kEarthRadiusUs76_m + altitude_m);
  return {rho, rho * dlnrho_dH * ratio * ratio};
}

Us76Atmosphere::Us76Atmosphere() {
  // Clamped cubic spline in ln(rho): slope at 86 km from the lower model,
  // natural (zero curvature) at the last knot.
  const DensitySample at86 = EvaluateLower(kUpperStart_m);
  std::vector<double>& z = upper_.z_m;
  std::vector<double>& y = upper_.y;
  z.push_back(kUpperStart_m);
  y.push_back(std::log(at86.density_kg_m3));
  for (std::size_t i = 0; i < kUpperKnots_m.size(); ++i) {
    z.push_back(kUpperKnots_m[i]);
    y.push_back(std::log(kUpperDensities[i]));
  }
  const std::size_t n = z.size();
  const double slope0 = at86.density_gradient_kg_m4 / at86.density_kg_m3;
  // Solve for the second derivatives M_i (tridiagonal system, Thomas algorithm).
  std::vector<double> a(n, 0.0), b(n, 0.0), c(n, 0.0), d(n, 0.0);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double h0 = z[i] - z[i - 1];
    const double h1 = z[i + 1] - z[i];
    a[i] = h0 / 6.0;
    b[i] = (h0 + h1) / 3.0;
    c[i] = h1 / 6.0;
    d[i] = (y[i + 1] - y[i]) / h1 - (y[i] - y[i - 1]) / h0;
  }
  const double hfirst = z[1] - z[0];
  b[0] = hfirst / 3.0;
  c[0] = hfirst / 6.0;
  d[0] = (y[1] - y[0]) / hfirst - slope0;
  b[n - 1] = 1.0;  // natural end: M_{n-1} = 0
  d[n - 1] = 0.0;
  for (std::size_t i = 1; i < n; ++i) {
    const double w = a[i] / b[i - 1];
    b[i] -= w * c[i - 1];
    d[i] -= w * d[i - 1];
  }
  std::vector<double> second(n, 0.0);
  second[n - 1] = d[n - 1] / b[n - 1];
  for (std::size_t i = n - 1; i-- > 0;) second[i] = (d[i] - c[i] * second[i + 1]) / b[i];
  upper_.m = second;  // store second derivatives
}

DensitySample Us76Atmosphere::Evaluate(double altitude_m) const {
  if (altitude_m <= kUpperStart_m) return EvaluateLower(altitude_m);
  const std::vector<double>& z = upper_.z_m;
  const std::vector<double>& y = upper_.y;
  const std::vector<double>& m2 = upper_.m;
  const std::size_t n = z.size();
  if (altitude_m >= z[n - 1]) {
    // Exponential continuation with the spline's end slope.
    const double h = z[n - 1] - z[n - 2];
    const double slope = (y[n - 1] - y[n - 2]) / h + h * (2.0 * m2[n - 1] + m2[n - 2]) / 6.0;
    const double rho = std::exp(y[n - 1] + slope * (altitude_m - z[n - 1]));
    return {rho, rho * slope};
  }
  const auto it = std::upper_bound(z.begin(), z.end(), altitude_m);
  const std::size_t k = static_cast<std::size_t>(it - z.begin()) - 1;
  const double h = z[k + 1] - z[k];
  const double s = (z[k + 1] - altitude_m) / h;  // weight of the left knot
  const double t = 1.0 - s;
  const double lnrho = s * y[k] + t * y[k + 1] +
                       ((s * s * s - s) * m2[k] + (t * t * t - t) * m2[k + 1]) * h * h / 6.0;
  const double dlnrho = (y[k + 1] - y[k]) / h +
                        (-(3.0 * s * s - 1.0) * m2[k] + (3.0 * t * t - 1.0) * m2[k + 1]) * h / 6.0;
  const double rho = std::exp(lnrho);
  return {rho, rho * dlnrho};
}

std::shared_ptr<const AtmosphereModel> MakeUs76Atmosphere() {
  static const std::shared_ptr<const AtmosphereModel> shared = std::make_shared<Us76Atmosphere>();
  return shared;
}

std::shared_ptr<const AtmosphereModel> MakeExponentialAtmosphere(double density0_kg_m3,
                                                                 double scale_height_m,
                                                                 double temperature_K,
                                                                 GasProperties gas) {
  return std::make_shared<ExponentialAtmosphere>(density0_kg_m3, scale_height_m, temperature_K,
                                                 gas);
}

}  // namespace corridor::models
