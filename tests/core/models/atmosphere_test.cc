// Tests of core/models/atmosphere.cc against the published 1976 U.S. Standard
// Atmosphere tables (geometric altitude) and against finite differences.
#include "core/models/atmosphere.h"

#include <gtest/gtest.h>

#include <cmath>

namespace corridor::models {
namespace {

struct TableRow {
  double altitude_m;
  double density_kg_m3;
};

// U.S. Standard Atmosphere 1976, Table I (geometric altitude), four or five
// significant figures as printed. Values at 25, 50, 75 and 100 km are the
// benchmark's reference densities.
constexpr TableRow kTable[] = {
    {0.0, 1.2250},        {1000.0, 1.1117},     {2000.0, 1.0066},     {5000.0, 0.73643},
    {8000.0, 0.52579},    {10000.0, 0.41351},   {11000.0, 0.36480},   {15000.0, 0.19476},
    {20000.0, 8.8910e-2}, {25000.0, 4.0084e-2}, {30000.0, 1.8410e-2}, {32000.0, 1.3555e-2},
    {40000.0, 3.9957e-3}, {50000.0, 1.0269e-3}, {60000.0, 3.0968e-4}, {70000.0, 8.2829e-5},
    {75000.0, 3.9921e-5}, {80000.0, 1.8458e-5}, {86000.0, 6.958e-6},  {90000.0, 3.416e-6},
    {95000.0, 1.393e-6},  {100000.0, 5.604e-7}, {110000.0, 9.708e-8}, {115000.0, 4.289e-8},
    {120000.0, 2.222e-8},
};

TEST(Us76Atmosphere, MatchesPublishedTable) {
  const Us76Atmosphere atm;
  for (const TableRow& row : kTable) {
    const double rho = atm.Density(row.altitude_m);
    // The table prints 4-5 significant figures: half a unit in the last place
    // is at most 1.3e-4 relative; allow 3e-4.
    EXPECT_NEAR(rho / row.density_kg_m3, 1.0, 3e-4) << "altitude " << row.altitude_m << " m";
  }
}

TEST(Us76Atmosphere, GeometricNotGeopotentialAt75km) {
  // 3.4861e-5 is the 75 km geopotential value: a classic trap.
  const Us76Atmosphere atm;
  EXPECT_GT(std::abs(atm.Density(75000.0) - 3.4861e-5), 4e-6);
}

TEST(Us76Atmosphere, TemperatureLayers) {
  // Standard molecular-scale temperatures at layer bases (geopotential bases
  // converted to geometric altitude).
  EXPECT_NEAR(Us76Atmosphere::LowerTemperatureK(0.0), 288.15, 1e-9);
  EXPECT_NEAR(Us76Atmosphere::LowerTemperatureK(11019.1), 216.65, 0.01);
  EXPECT_NEAR(Us76Atmosphere::LowerTemperatureK(25000.0), 221.552, 0.01);
  EXPECT_NEAR(Us76Atmosphere::LowerTemperatureK(47350.1), 270.65, 0.01);
  EXPECT_NEAR(Us76Atmosphere::LowerTemperatureK(71802.0), 214.65, 0.01);
}

TEST(Us76Atmosphere, GradientMatchesFiniteDifferences) {
  const Us76Atmosphere atm;
  for (double h = 500.0; h <= 160000.0; h += 1370.0) {
    const double step = 1.0;
    const double fd = (atm.Density(h + step) - atm.Density(h - step)) / (2.0 * step);
    const double analytic = atm.Evaluate(h).density_gradient_kg_m4;
    EXPECT_NEAR(analytic / fd, 1.0, 1e-6) << "altitude " << h;
  }
}

TEST(Us76Atmosphere, ContinuousAcrossLayerBoundariesAnd86km) {
  const Us76Atmosphere atm;
  for (double h : {11019.1, 20063.1, 32161.9, 47350.1, 51412.5, 71802.0, 86000.0, 150000.0}) {
    const DensitySample below = atm.Evaluate(h - 1e-3);
    const DensitySample above = atm.Evaluate(h + 1e-3);
    EXPECT_NEAR(below.density_kg_m3 / above.density_kg_m3, 1.0, 1e-6) << h;
    // The gradient may kink at layer bases (lapse rate changes) but not at
    // 86 km, where the spline is clamped to the lower model's slope.
    if (h == 86000.0 || h == 150000.0) {
      EXPECT_NEAR(below.density_gradient_kg_m4 / above.density_gradient_kg_m4, 1.0, 1e-5) << h;
    }
  }
}

TEST(Us76Atmosphere, MonotoneDecreasing) {
  const Us76Atmosphere atm;
  double previous = atm.Density(0.0);
  for (double h = 250.0; h <= 200000.0; h += 250.0) {
    const double rho = atm.Density(h);
    EXPECT_LT(rho, previous) << h;
    EXPECT_LT(atm.Evaluate(h).density_gradient_kg_m4, 0.0) << h;
    previous = rho;
  }
}

TEST(ExponentialAtmosphere, AnalyticValuesAndGradient) {
  const ExponentialAtmosphere atm(1.225, 7200.0);
  EXPECT_DOUBLE_EQ(atm.Density(0.0), 1.225);
  EXPECT_NEAR(atm.Density(7200.0), 1.225 / std::exp(1.0), 1e-15);
  const DensitySample s = atm.Evaluate(30000.0);
  EXPECT_NEAR(s.density_gradient_kg_m4, -s.density_kg_m3 / 7200.0, 1e-18);
}

}  // namespace
}  // namespace corridor::models
