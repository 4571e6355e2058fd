// The dispersed environment: the density multiplier of an altitude profile
// interpolated by hand, and the validation of the multipliers.
#include "core/models/environment.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/common/error.h"

namespace corridor::models {
namespace {

TEST(EnvironmentDispersion, ProfileInterpolatesLinearlyAndHoldsAtTheEnds) {
  EnvironmentDispersion e;
  e.density_multiplier = 2.0;
  e.density_profile_altitude_m = {10e3, 30e3, 70e3};
  e.density_profile_multiplier = {1.1, 0.9, 1.3};
  // 20 km: halfway between 1.1 and 0.9 -> 1.0; 60 km: 3/4 of the way from
  // 0.9 to 1.3 -> 1.2; times the constant multiplier 2.
  EXPECT_DOUBLE_EQ(e.DensityMultiplier(20e3), 2.0);
  EXPECT_DOUBLE_EQ(e.DensityMultiplier(60e3), 2.4);
  EXPECT_DOUBLE_EQ(e.DensityMultiplier(30e3), 1.8);
  EXPECT_DOUBLE_EQ(e.DensityMultiplier(0.0), 2.2);
  EXPECT_DOUBLE_EQ(e.DensityMultiplier(10e3), 2.2);
  EXPECT_DOUBLE_EQ(e.DensityMultiplier(120e3), 2.6);
  EXPECT_NO_THROW(e.Validate());
  EXPECT_FALSE(e.IsNominal());
}

TEST(EnvironmentDispersion, WithoutAProfileTheMultiplierIsConstant) {
  EnvironmentDispersion e;
  EXPECT_TRUE(e.IsNominal());
  EXPECT_DOUBLE_EQ(e.DensityMultiplier(45e3), 1.0);
  e.density_multiplier = 0.95;
  EXPECT_DOUBLE_EQ(e.DensityMultiplier(45e3), 0.95);
  EXPECT_FALSE(e.IsNominal());
  EnvironmentDispersion lift;
  lift.lift_multiplier = 1.05;
  EXPECT_FALSE(lift.IsNominal());
  EnvironmentDispersion actuator;
  actuator.actuator_time_constant_multiplier = 2.0;
  EXPECT_FALSE(actuator.IsNominal());
}

TEST(EnvironmentDispersion, ValidateRejectsBadProfilesAndMultipliers) {
  EnvironmentDispersion lengths;
  lengths.density_profile_altitude_m = {0.0, 1e3};
  lengths.density_profile_multiplier = {1.0};
  EXPECT_THROW(lengths.Validate(), ApiError);
  EnvironmentDispersion order;
  order.density_profile_altitude_m = {0.0, 0.0};
  order.density_profile_multiplier = {1.0, 1.0};
  EXPECT_THROW(order.Validate(), ApiError);
  EnvironmentDispersion negative;
  negative.density_profile_altitude_m = {0.0, 1e3};
  negative.density_profile_multiplier = {1.0, -0.1};
  EXPECT_THROW(negative.Validate(), ApiError);
  EnvironmentDispersion nan_value;
  nan_value.density_profile_altitude_m = {0.0};
  nan_value.density_profile_multiplier = {std::nan("")};
  EXPECT_THROW(nan_value.Validate(), ApiError);
  for (double EnvironmentDispersion::*m :
       {&EnvironmentDispersion::density_multiplier, &EnvironmentDispersion::lift_multiplier,
        &EnvironmentDispersion::drag_multiplier, &EnvironmentDispersion::heat_rate_multiplier,
        &EnvironmentDispersion::actuator_time_constant_multiplier}) {
    EnvironmentDispersion e;
    e.*m = 0.0;
    EXPECT_THROW(e.Validate(), ApiError);
  }
}

}  // namespace
}  // namespace corridor::models
