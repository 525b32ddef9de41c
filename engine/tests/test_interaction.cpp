// Pair interaction: Eq. (5)-(6) and (8) against a hand computation; momentum conservation.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "physics_fixture.h"
#include "test_util.h"

using namespace wcf;

// Two fluid particles approaching each other: acceleration and drho/dt of particle 0 from
// Eqs. (5), (6), (8) evaluated by hand in double precision.
TEST(Interaction, TwoParticlesMatchHandComputation) {
  test::TankGeometry g;
  RunConfig c = test::tank_config(g, EosKind::morris, BoundaryKind::mdbc, DiffusionKind::none);
  c.visc_alpha = 0.1;
  const double h = c.h, m = c.mass_fluid, c0 = c.c0, rho0 = c.rho0, grav = c.gravity;
  const auto ph = test::physics_of(c, EosMorris::make(rho0, c0, grav), NoDensityDiffusion{});
  ParticleSet ps;
  const double xa = 0.30, za = 0.20, xb = 0.33, zb = 0.21;
  const float ua = 0.4f, wa = -0.1f, ub = -0.2f, wb = 0.05f, ra = 1003.f, rb = 998.f;
  ps.push_back(0, kFluid, xa, za, ua, wa, float(ra - rho0));  // the engine carries rho - rho0
  ps.push_back(1, kFluid, xb, zb, ub, wb, float(rb - rho0));
  test::PhysicsFixture<decltype(ph)> f(c, ph, ps);
  const InteractionResult r = f.fluid(0);
  ASSERT_EQ(r.pairs, 1u);

  const double dx = xa - xb, dz = za - zb, r2 = dx * dx + dz * dz, rr = std::sqrt(r2);
  const double q = rr / h, alpha_d = 7.0 / (4.0 * M_PI * h * h);
  const double fgrad = -5.0 * alpha_d / (h * h) * std::pow(1 - q / 2, 3);
  const double pa = c0 * c0 * (ra - rho0), pb = c0 * c0 * (rb - rho0);
  const double vr = (ua - ub) * dx + (wa - wb) * dz;
  ASSERT_LT(vr, 0);  // approaching: viscosity active
  const double mu = h * vr / (r2 + 0.01 * h * h);
  const double pi = -c.visc_alpha * c0 * mu / (0.5 * (ra + rb));
  const double coef = m * ((pa + pb) / (double(ra) * rb) + pi) * fgrad;
  const double ax = -coef * dx, az = -coef * dz - grav;
  const double drho = ra * (m / rb) * vr * fgrad;
  EXPECT_NEAR(r.ax, ax, 1e-4 * std::fabs(ax) + 1e-6);
  EXPECT_NEAR(r.az, az, 1e-4 * std::fabs(az) + 1e-6);
  EXPECT_NEAR(r.drho, drho, 1e-4 * std::fabs(drho));
  EXPECT_NEAR(r.mu_max, std::fabs(mu), 1e-5 * std::fabs(mu));
}

// Without gravity, the pair forces are antisymmetric: sum_a m_a a_a = 0 for any state.
TEST(Interaction, MomentumIsConserved) {
  test::TankGeometry g;
  RunConfig c = test::tank_config(g, EosKind::tait);
  c.gravity = 0;
  c.domain_xmin = -0.1;
  c.domain_xmax = 0.5;
  c.domain_zmin = -0.1;
  c.domain_zmax = 0.5;
  const auto ph = test::physics_of(c, EosTait::make(c.rho0, c.c0, 7.0, 0.0),
                                   FourtakasDiffusion::make(c.delta, c.h));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> jit(-0.2 * g.dp, 0.2 * g.dp);
  std::uniform_real_distribution<float> vel(-0.5f, 0.5f), den(-10.f, 10.f);  // rho - rho0
  ParticleSet ps;
  for (int j = 0; j < 15; ++j)
    for (int i = 0; i < 15; ++i)
      ps.push_back(ps.size(), kFluid, (i + 0.5) * g.dp + jit(rng), (j + 0.5) * g.dp + jit(rng),
                   vel(rng), vel(rng), den(rng));
  test::PhysicsFixture<decltype(ph)> f(c, ph, ps);
  double px = 0, pz = 0, scale = 0;
  for (std::uint32_t a = 0; a < f.ps.size(); ++a) {
    const InteractionResult r = f.fluid(a);
    px += c.mass_fluid * r.ax;
    pz += c.mass_fluid * r.az;
    scale += c.mass_fluid * std::hypot(r.ax, r.az);
  }
  EXPECT_GT(scale, 0.0);
  EXPECT_LT(std::fabs(px), 1e-5 * scale);
  EXPECT_LT(std::fabs(pz), 1e-5 * scale);
}
