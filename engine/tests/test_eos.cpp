// Equations of state, Eqs. (11)-(12): round trips, sound speed, hydrostatic differences.
#include <gtest/gtest.h>

#include <cmath>

#include "physics/eos.h"

using namespace wcf;

// The EOS takes and gives rho_dev = rho - rho0 (eos.h).
TEST(Eos, MorrisRoundTripAndValues) {
  const auto e = EosMorris::make(1000.0, 20.0, 9.81);
  for (float dev : {-50.f, -1.f, 0.f, 3.5f, 80.f}) {
    EXPECT_NEAR(e.dev_from_pressure(e.pressure_from_dev(dev)), dev, 1e-6f * (1.f + std::fabs(dev)));
    EXPECT_NEAR(e.pressure_from_dev(dev), 400.0 * dev, 1e-4 * (1.0 + std::fabs(dev)));  // Eq. (12)
    EXPECT_EQ(e.sound_speed_from_dev(dev), 20.f);
  }
}

TEST(Eos, TaitRoundTripAndValues) {
  const double c0 = 30.0, rho0 = 1000.0, gamma = 7.0;
  const auto e = EosTait::make(rho0, c0, gamma, 9.81);
  const double b = c0 * c0 * rho0 / gamma;
  for (float dev : {-20.f, 0.f, 10.f, 50.f}) {
    const double rho = rho0 + dev;
    const double p_exact = b * (std::pow(rho / rho0, gamma) - 1.0);  // Eq. (11)
    EXPECT_NEAR(e.pressure_from_dev(dev), p_exact, 1e-6 * b);
    EXPECT_NEAR(e.dev_from_pressure(e.pressure_from_dev(dev)), dev, 1e-4f);
    EXPECT_NEAR(e.sound_speed_from_dev(dev), c0 * std::pow(rho / rho0, 3.0), 1e-5 * c0);
  }
  // c^2 = dP/drho (finite difference)
  const float r = 20.f, d = 0.5f;
  const double dpdrho = (e.pressure_from_dev(r + d) - e.pressure_from_dev(r - d)) / (2.0 * d);
  EXPECT_NEAR(std::sqrt(dpdrho), e.sound_speed_from_dev(r), 1e-3 * c0);
}

// Why the engine carries rho - rho0: in float, rho = 1000.7 kg/m^3 resolves 6.1e-5 kg/m^3
// (0.73 Pa at c0 = 109.6 m/s, the paper's), rho_dev = 0.7 resolves 6e-8 (7e-4 Pa). A pressure
// step of 0.1 Pa (rho0 g dz at dz = 10 microns) is kept by both EOS within 2 % through rho_dev
// and lost entirely through the full density.
TEST(Eos, DeviationResolvesSubUlpPressureSteps) {
  const double rho0 = 1000.0, c0 = 109.6, g = 9.81;
  const double dev_base = 0.7, dp_pa = 0.1;
  const double ddev = dp_pa / (c0 * c0);  // 8.3e-6 kg/m^3, below half an ulp of 1000.7f
  const auto m = EosMorris::make(rho0, c0, g);
  const auto t = EosTait::make(rho0, c0, 7.0, g);
  const float lo = static_cast<float>(dev_base), hi = static_cast<float>(dev_base + ddev);
  EXPECT_NEAR(m.pressure_from_dev(hi) - m.pressure_from_dev(lo), dp_pa, 0.02 * dp_pa);
  EXPECT_NEAR(t.pressure_from_dev(hi) - t.pressure_from_dev(lo), dp_pa, 0.02 * dp_pa);
  // the same step through a float full density: rounded away
  const float rho_lo = static_cast<float>(rho0 + dev_base), rho_hi = static_cast<float>(rho0 + dev_base + ddev);
  EXPECT_EQ(rho_lo, rho_hi);
}

// rho^H_ab = rho_H(z_b) - rho_H(z_a) for a hydrostatic column (reference rho0 at z_a).
TEST(Eos, HydrostaticDensityDifference) {
  const double g = 9.81, rho0 = 1000, c0 = 25;
  const auto m = EosMorris::make(rho0, c0, g);
  EXPECT_NEAR(m.hydrostatic_density_difference(0.05f), rho0 * g * 0.05 / (c0 * c0), 1e-5);
  const auto t = EosTait::make(rho0, c0, 7.0, g);
  // b lies dz below a at the surface: its density is the Tait density at pressure rho0 g dz.
  const float dz = 0.04f;
  EXPECT_NEAR(t.hydrostatic_density_difference(dz), t.dev_from_pressure(float(rho0 * g * dz)), 1e-5);
  // series branch (|x| < 0.02) and powf branch agree with the closed form in double
  const double b = c0 * c0 * rho0 / 7.0;
  for (double z : {-0.08, -0.01, 0.003, 0.05, 0.08, 2.0, -2.0}) {
    const double exact = rho0 * (std::pow(1.0 + rho0 * g * z / b, 1.0 / 7.0) - 1.0);
    EXPECT_NEAR(t.hydrostatic_density_difference(float(z)), exact, 1e-4 * std::fabs(exact) + 1e-5)
        << "z_ab = " << z;
  }
}
