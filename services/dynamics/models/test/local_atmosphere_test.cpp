// LocalAtmosphere: the dynamics' extrapolation of the environment's sample
// (value and altitude gradient) across its sub-steps, against the exact
// exponential profile and its limits.
#include "edl/dyn/local_atmosphere.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace edl::dyn {
namespace {

TEST(LocalAtmosphereNominal, ExponentialProfileIsExtrapolatedExactly) {
  const double rho0 = 0.020, H = 11.1e3;  // NSSDC exponential Mars atmosphere
  LocalAtmosphere a;
  a.alt0 = 30e3;
  a.density = rho0 * std::exp(-a.alt0 / H);
  a.ddensity_dalt = -a.density / H;
  for (double alt : {0.0, 25e3, 30e3, 31.5e3, 60e3, 125e3}) {
    const double expected = rho0 * std::exp(-alt / H);
    EXPECT_NEAR(a.DensityAt(alt), expected, 1e-13 * expected) << alt;
  }
}

TEST(LocalAtmosphereNominal, ZeroDensityStaysZeroAndSoundSpeedIsLinearFloored) {
  LocalAtmosphere a;
  a.density = 0.0;
  a.ddensity_dalt = 1e-3;
  EXPECT_EQ(a.DensityAt(-5e3), 0.0);
  EXPECT_EQ(a.DensityAt(5e3), 0.0);
  a.alt0 = 1000.0;
  a.speed_of_sound = 230.0;
  a.dspeed_of_sound_dalt = -0.002;
  EXPECT_NEAR(a.SpeedOfSoundAt(6000.0), 220.0, 1e-12);
  EXPECT_NEAR(a.SpeedOfSoundAt(0.0), 232.0, 1e-12);
  EXPECT_EQ(a.SpeedOfSoundAt(1e9), LocalAtmosphere::kMinSpeedOfSound);
}

}  // namespace
}  // namespace edl::dyn
