// Equations of state, Eqs. (11)-(12): round trips, sound speed, hydrostatic differences.
#include <gtest/gtest.h>

#include <cmath>

#include "physics/eos.h"

using namespace wcf;

TEST(Eos, MorrisRoundTripAndValues) {
  const auto e = EosMorris::make(1000.0, 20.0, 9.81);
  for (float rho : {950.f, 999.f, 1000.f, 1003.5f, 1080.f}) {
    EXPECT_NEAR(e.density(e.pressure(rho)), rho, 1e-4f);
    EXPECT_NEAR(e.pressure(rho), 400.0 * (rho - 1000.0), 1e-2);  // Eq. (12)
    EXPECT_EQ(e.sound_speed(rho), 20.f);
  }
}

TEST(Eos, TaitRoundTripAndValues) {
  const double c0 = 30.0, rho0 = 1000.0, gamma = 7.0;
  const auto e = EosTait::make(rho0, c0, gamma, 9.81);
  const double b = c0 * c0 * rho0 / gamma;
  for (float rho : {980.f, 1000.f, 1010.f, 1050.f}) {
    const double p_exact = b * (std::pow(rho / rho0, gamma) - 1.0);  // Eq. (11)
    EXPECT_NEAR(e.pressure(rho), p_exact, 1e-4 * b);
    EXPECT_NEAR(e.density(e.pressure(rho)), rho, 2e-3f);
    EXPECT_NEAR(e.sound_speed(rho), c0 * std::pow(rho / rho0, 3.0), 1e-4 * c0);
  }
  // c^2 = dP/drho (finite difference)
  const float r = 1020.f, d = 0.5f;
  const double dpdrho = (e.pressure(r + d) - e.pressure(r - d)) / (2.0 * d);
  EXPECT_NEAR(std::sqrt(dpdrho), e.sound_speed(r), 1e-3 * c0);
}

// rho^H_ab = rho_H(z_b) - rho_H(z_a) for a hydrostatic column (reference rho0 at z_a).
TEST(Eos, HydrostaticDensityDifference) {
  const double g = 9.81, rho0 = 1000, c0 = 25;
  const auto m = EosMorris::make(rho0, c0, g);
  EXPECT_NEAR(m.hydrostatic_density_difference(0.05f), rho0 * g * 0.05 / (c0 * c0), 1e-5);
  const auto t = EosTait::make(rho0, c0, 7.0, g);
  // b lies dz below a at the surface: its density is the Tait density at pressure rho0 g dz.
  const float dz = 0.04f;
  EXPECT_NEAR(t.hydrostatic_density_difference(dz), t.density(float(rho0 * g * dz)) - rho0, 1e-3);
  // series branch (|x| < 0.02) and powf branch agree with the closed form in double
  const double b = c0 * c0 * rho0 / 7.0;
  for (double z : {-0.08, -0.01, 0.003, 0.05, 0.08, 2.0, -2.0}) {
    const double exact = rho0 * (std::pow(1.0 + rho0 * g * z / b, 1.0 / 7.0) - 1.0);
    EXPECT_NEAR(t.hydrostatic_density_difference(float(z)), exact, 1e-4 * std::fabs(exact) + 1e-5)
        << "z_ab = " << z;
  }
}
