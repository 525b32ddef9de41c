// The hydrostatic pressure reference of Eq. (5) (physics/hydrostatic_reference.h): the profile and
// its exact gradient, and what it does to the pair sum on a lattice whose row slid sideways.
#include <gtest/gtest.h>

#include <cmath>

#include "physics_fixture.h"
#include "test_util.h"

using namespace wcf;

// P_ref is 0 above top, rho0 g (top - z - blend/2) below top - blend, the quadratic between; it and
// its slope are continuous, and upward_gradient is -dP_ref/dz (central differences).
TEST(HydrostaticReference, ProfileIsC1AndItsGradientExact) {
  HydrostaticReference r;
  r.top = 1.0f;
  r.blend = 0.2f;
  r.rho0_g = 9810.f;
  EXPECT_EQ(r.pressure(1.0f), 0.f);
  EXPECT_EQ(r.pressure(1.3f), 0.f);
  EXPECT_EQ(r.upward_gradient(1.05f), 0.f);
  EXPECT_NEAR(r.pressure(0.5f), 9810.f * (0.5f - 0.1f), 1e-2f);
  EXPECT_NEAR(r.pressure(0.9f), 9810.f * 0.01f / 0.4f, 1e-3f);  // s = 0.1 in the join: s^2/(2 blend)
  const float eps = 1e-3f;
  for (float z : {0.2f, 0.79f, 0.81f, 0.85f, 0.95f, 0.999f}) {
    const float fd = -(r.pressure(z + eps) - r.pressure(z - eps)) / (2 * eps);
    EXPECT_NEAR(r.upward_gradient(z), fd, 2e-3f * 9810.f) << "z = " << z;
  }
  const float zj = 0.8f;  // the join's foot: value and slope from both sides
  EXPECT_NEAR(r.pressure(zj - 1e-4f), r.pressure(zj + 1e-4f), 2.f);
  EXPECT_NEAR(r.upward_gradient(zj - 1e-4f), r.upward_gradient(zj + 1e-4f), 10.f);
  HydrostaticReference off;  // rho0_g 0
  EXPECT_FALSE(off.on());
  EXPECT_EQ(off.pressure(-5.f), 0.f);
  EXPECT_EQ(off.upward_gradient(-5.f), 0.f);
}

namespace {

// A square lattice of still water in hydrostatic balance (no walls), with row `shifted_row`
// moved by `shift` dp in x: the start of a sheared lattice's rows sliding over each other.
ParticleSet sheared_lattice(const RunConfig& c, int nx, int nz, int shifted_row, double shift) {
  ParticleSet ps;
  for (int j = 0; j < nz; ++j)
    for (int i = 0; i < nx; ++i) {
      const double z = (j + 0.5) * c.dp;
      const double x = (i + 0.5 + (j == shifted_row ? shift : 0.0)) * c.dp;
      ps.push_back(ps.size(), kFluid, x, z, 0.f, 0.f, test::hydrostatic_dev(c, z));
    }
  return ps;
}

}  // namespace

// Eq. (5)'s pair sum on a lattice whose row slid by 0.1 dp pushes that row sideways with a force
// proportional to the pressure (2 P grad C, hydrostatic_reference.h). With the reference equal to
// the still water's pressure that force goes (the pressures left are the EOS's rounding), and the
// vertical balance is the exact one, g (rho0/rho - 1) less gravity's share; a particle whose kernel
// stays above `top` gets the same bits as without the reference.
TEST(HydrostaticReference, TakesThePressureOutOfTheLatticeForce) {
  test::TankGeometry g;
  g.depth = 0.62;
  g.length = 0.62;
  RunConfig c = test::tank_config(g, EosKind::morris, BoundaryKind::mdbc, DiffusionKind::none);
  c.visc_alpha = 0;
  const int n = 31, row = 10;  // the slid row 0.21 m below the surface, its kernel clear of it
  const ParticleSet ps = sheared_lattice(c, n, n, row, 0.1);
  const auto eos = EosMorris::make(c.rho0, c.c0, c.gravity);
  const auto plain = test::physics_of(c, eos, NoDensityDiffusion{});
  RunConfig cr = c;
  cr.pressure_reference = true;
  cr.pressure_reference_blend = 0.1;
  cr.pressure_reference_top = g.depth + 0.5 * cr.pressure_reference_blend;  // P_ref = rho0 g (d - z) below
  const auto ref = test::physics_of(cr, eos, NoDensityDiffusion{});
  ASSERT_TRUE(ref.pressure_reference.on());
  test::PhysicsFixture<decltype(plain)> fp(c, plain, ps);
  test::PhysicsFixture<decltype(ref)> fr(cr, ref, ps);
  const std::uint32_t a = row * n + n / 2;  // mid-row of the slid row
  const InteractionResult rp = fp.fluid(a), rr = fr.fluid(a);
  EXPECT_GT(std::fabs(rp.ax), 1e-3 * c.gravity) << "the lattice force the reference is for";
  EXPECT_LT(std::fabs(rr.ax), 1e-2 * std::fabs(rp.ax)) << "plain " << rp.ax << ", with reference " << rr.ax;
  const double rho_a = c.rho0 + ps.rho_dev[a];
  const double exact_az = c.gravity * (c.rho0 / rho_a - 1.0);
  EXPECT_NEAR(rr.az, exact_az, 1e-4 * c.gravity);
  // An unslid interior particle: with the reference it is in the exact balance; the plain sum of
  // the hydrostatic pressure falls short of it by the lattice's first kernel moment (1.5 % of g at
  // h = 2.12 dp: the plain start settles, the reference's does not).
  const std::uint32_t b = (row + 6) * n + n / 2;
  const double exact_bz = c.gravity * (c.rho0 / (c.rho0 + ps.rho_dev[b]) - 1.0);
  EXPECT_NEAR(fr.fluid(b).az, exact_bz, 1e-4 * c.gravity);
  EXPECT_NEAR(fp.fluid(b).az, exact_bz, 3e-2 * c.gravity);
  // Above top + 2h nothing changes: the surface row.
  RunConfig cl = cr;
  cl.pressure_reference_top = g.depth - 2.0 * c.h - 3.0 * c.dp;
  const auto low = test::physics_of(cl, eos, NoDensityDiffusion{});
  test::PhysicsFixture<decltype(low)> fl(cl, low, ps);
  const std::uint32_t s = (n - 1) * n + n / 2;
  EXPECT_EQ(fl.fluid(s).ax, fp.fluid(s).ax);
  EXPECT_EQ(fl.fluid(s).az, fp.fluid(s).az);
}
