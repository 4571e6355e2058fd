#pragma once
// Atmosphere models: density, the speed of sound and their altitude
// derivatives on geometric altitude.
//
// Models are pure, const and thread-safe: one instance may be shared by every
// worker thread of a campaign. Each returns the density and d(density)/dh of
// the same model, so linearizations are consistent with what the plant flies;
// the same holds for the speed of sound, which Mach-dependent aerodynamics
// (aerodynamics.h) read.

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "core/models/aerodynamics.h"

namespace corridor::models {

struct DensitySample {
  double density_kg_m3 = 0.0;
  double density_gradient_kg_m4 = 0.0;  // d(density)/d(altitude)
};

class AtmosphereModel {
 public:
  virtual ~AtmosphereModel() = default;
  // Density and its derivative at geometric altitude `altitude_m`. Defined for
  // every finite altitude (see each model for its range of validity).
  virtual DensitySample Evaluate(double altitude_m) const = 0;
  // The local speed of sound sqrt(gamma R T) and its altitude derivative.
  virtual SoundSpeed SpeedOfSound(double altitude_m) const = 0;
  virtual std::string Describe() const = 0;
  double Density(double altitude_m) const { return Evaluate(altitude_m).density_kg_m3; }
};

// The gas of an atmosphere, for the speed of sound a = sqrt(gamma R T).
struct GasProperties {
  double gas_constant_J_kg_K = 287.053;  // specific gas constant R (dry air)
  double heat_capacity_ratio = 1.4;      // gamma (dry air)
};

// rho(h) = rho0 exp(-h / hs), isothermal at `temperature_K`.
class ExponentialAtmosphere final : public AtmosphereModel {
 public:
  ExponentialAtmosphere(double density0_kg_m3, double scale_height_m, double temperature_K = 288.15,
                        GasProperties gas = {});
  DensitySample Evaluate(double altitude_m) const override;
  SoundSpeed SpeedOfSound(double altitude_m) const override;
  std::string Describe() const override;

 private:
  double density0_kg_m3_;
  double scale_height_m_;
  double sound_speed_m_s_;
};

// An atmosphere from a table of (altitude, density, temperature): density is
// interpolated linearly in ln(density) (exponential between rows), the
// temperature linearly. Beyond the ends the density continues exponentially
// with the scale height of the end interval and the temperature is held.
class TableAtmosphere final : public AtmosphereModel {
 public:
  // ApiError unless altitudes increase strictly (two rows or more) and every
  // density and temperature is positive.
  TableAtmosphere(std::vector<double> altitude_m, std::vector<double> density_kg_m3,
                  std::vector<double> temperature_K, GasProperties gas, std::string source);
  DensitySample Evaluate(double altitude_m) const override;
  SoundSpeed SpeedOfSound(double altitude_m) const override;
  std::string Describe() const override { return "table(" + source_ + ")"; }

 private:
  std::vector<double> z_m_, ln_rho_;
  LinearTable1D temperature_;
  GasProperties gas_;
  std::string source_;
};

// Reads an atmosphere table: a CSV file (table.h) with the columns
// altitude_m, density_kg_m3 and temperature_K (any order, no others).
// Throws InputError naming file, line and column for a bad table, a
// non-increasing altitude or a density or temperature that is not positive.
std::shared_ptr<const AtmosphereModel> LoadTableAtmosphere(const std::string& path,
                                                           GasProperties gas);
// The same for a table already read (ParseCsvTable of a stored copy).
std::shared_ptr<const AtmosphereModel> TableAtmosphereOf(const CsvTable& table, GasProperties gas);

// The 1976 U.S. Standard Atmosphere on geometric altitude.
//
// From 0 to 86 km it is the standard's exact definition: seven layers of
// linear molecular-scale temperature in geopotential altitude, hydrostatic
// pressure, density from the perfect-gas law with the sea-level molecular
// weight. From 86 to 150 km, where the standard integrates the diffusion of
// each species, the model interpolates the standard's published density table
// (90, 95, 100, 110, 115, 120, 130 and 150 km; the 86 km value is the lower
// model's own, 6.958e-6 kg/m^3) with a cubic spline in ln(density) whose
// slope at 86 km equals the lower model's, so density and its gradient are
// continuous everywhere (docs/models.md gives the interpolation error
// between knots). Above 150 km the density decays
// exponentially with the spline's scale height at 150 km. Below 0 m the
// lowest layer is extended (the formulas remain valid to about -5 km).
class Us76Atmosphere final : public AtmosphereModel {
 public:
  Us76Atmosphere();
  DensitySample Evaluate(double altitude_m) const override;
  // From the molecular-scale temperature below 86 km (the standard tabulates
  // the speed of sound only up to 86 km); held at its 86 km value above.
  SoundSpeed SpeedOfSound(double altitude_m) const override;
  std::string Describe() const override { return "us76"; }

  // Temperature (K) of the lower model (molecular-scale temperature) for
  // 0 <= altitude_m <= 86 km; used by tests against the standard's tables.
  static double LowerTemperatureK(double altitude_m);

 private:
  struct Spline {
    std::vector<double> z_m, y, m;  // knots, ln(density), slopes d ln(rho)/dz
  };
  DensitySample EvaluateLower(double altitude_m) const;
  Spline upper_;
};

// Factories of the two analytic models (`atmosphere.model: us76` and
// `exponential` in a mission file).
std::shared_ptr<const AtmosphereModel> MakeUs76Atmosphere();
std::shared_ptr<const AtmosphereModel> MakeExponentialAtmosphere(double density0_kg_m3,
                                                                 double scale_height_m,
                                                                 double temperature_K = 288.15,
                                                                 GasProperties gas = {});

}  // namespace corridor::models
