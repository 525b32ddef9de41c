// Fourtakas density diffusion (Eqs. 9-10): zero for a hydrostatic field, diffusive sign.
#include <gtest/gtest.h>

#include <cmath>

#include "physics_fixture.h"
#include "test_util.h"

using namespace wcf;

namespace {

// Fluid only (no boundary particles): hydrostatic column, at rest.
ParticleSet hydrostatic_block(const RunConfig& c, int nx, int nz, double dp) {
  ParticleSet ps;
  std::uint32_t id = 0;
  for (int j = 0; j < nz; ++j)
    for (int i = 0; i < nx; ++i) {
      const double z = (j + 0.5) * dp;
      ps.push_back(id++, kFluid, (i + 0.5) * dp, z, 0.f, 0.f, test::hydrostatic_dev(c, z));
    }
  return ps;
}

}  // namespace

// At rest the continuity sum is zero, so drho/dt is the diffusion term alone. Near the free
// surface and the bottom of the block the neighbourhood is one-sided: the plain Molteni term
// (no hydrostatic part, g = 0 in the correction) is large there, the Fourtakas term vanishes.
TEST(DensityDiffusion, HydrostaticFieldGivesZero) {
  test::TankGeometry g;
  g.depth = 0.4;
  RunConfig c = test::tank_config(g);
  c.domain_xmin = -0.2;
  c.domain_xmax = 1.0;
  const int nx = 30, nz = 20;
  const auto ddt = FourtakasDiffusion::make(c.delta, c.h);
  const auto with_h = test::physics_of(c, EosMorris::make(c.rho0, c.c0, c.gravity), ddt);
  const auto without_h = test::physics_of(c, EosMorris::make(c.rho0, c.c0, 0.0), ddt);
  test::PhysicsFixture<decltype(with_h)> fh(c, with_h, hydrostatic_block(c, nx, nz, g.dp));
  test::PhysicsFixture<decltype(without_h)> f0(c, without_h, hydrostatic_block(c, nx, nz, g.dp));
  double max_plain = 0, max_corrected = 0;
  for (std::uint32_t a = 0; a < fh.ps.size(); ++a) {
    const double x = fh.ps.x[a];
    if (x < 0.1 || x > 0.5) continue;  // away from the block's side edges
    max_plain = std::max(max_plain, double(std::fabs(f0.fluid(a).drho)));
    max_corrected = std::max(max_corrected, double(std::fabs(fh.fluid(a).drho)));
  }
  EXPECT_GT(max_plain, 1.0);                  // kg/m^3/s: the uncorrected term is not small
  EXPECT_LT(max_corrected, 2e-3 * max_plain);  // the hydrostatic correction cancels it
}

// A density bump on a uniform lattice (g = 0): drho/dt < 0 at the bump, > 0 at its
// neighbours, the deviation decays under explicit steps, and sum V_a D_a = 0 (conservative).
TEST(DensityDiffusion, BumpDecays) {
  test::TankGeometry g;
  RunConfig c = test::tank_config(g);
  c.gravity = 0.0;
  c.domain_xmin = -0.1;
  c.domain_xmax = 0.5;
  c.domain_zmin = -0.1;
  c.domain_zmax = 0.5;
  const auto ph = test::physics_of(c, EosMorris::make(c.rho0, c.c0, 0.0),
                                   FourtakasDiffusion::make(c.delta, c.h));
  ParticleSet ps;
  const int n = 20;
  std::uint32_t bump = 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const bool centre = (i == n / 2 && j == n / 2);
      if (centre) bump = static_cast<std::uint32_t>(ps.size());
      ps.push_back(ps.size(), kFluid, (i + 0.5) * g.dp, (j + 0.5) * g.dp, 0.f, 0.f,
                   centre ? 2.f : 0.f);  // rho - rho0
    }
  test::PhysicsFixture<decltype(ph)> f(c, ph, ps);
  const double dt = 2e-4;
  double dev = 2.0;
  for (int step = 0; step < 20; ++step) {
    std::vector<float> d(f.ps.size());
    double vol_sum = 0, vol_abs = 0;
    for (std::uint32_t a = 0; a < f.ps.size(); ++a) {
      d[a] = f.fluid(a).drho;
      vol_sum += (c.mass_fluid / (c.rho0 + f.ps.rho_dev[a])) * d[a];
      vol_abs += (c.mass_fluid / (c.rho0 + f.ps.rho_dev[a])) * std::fabs(d[a]);
    }
    if (step == 0) {
      EXPECT_LT(d[bump], -1.0);
      EXPECT_GT(d[bump + 1], 0.0);
      EXPECT_GT(d[bump - n], 0.0);
    }
    EXPECT_LT(std::fabs(vol_sum), 1e-5 * vol_abs);
    for (std::uint32_t a = 0; a < f.ps.size(); ++a) f.ps.rho_dev[a] += float(dt * d[a]);
    f.refresh();
    const double new_dev = f.ps.rho_dev[bump];
    EXPECT_LT(new_dev, dev);
    dev = new_dev;
  }
  EXPECT_LT(dev, 1.5);
}
