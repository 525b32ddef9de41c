// Open boundaries (physics/inlet_profile.h, physics/open_boundary.h): the inlet velocity rules,
// the Liu-Liu density extrapolation into a buffer, the life-cycle decisions.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "physics/open_boundary.h"
#include "physics_fixture.h"
#include "test_util.h"

using namespace wcf;

TEST(InletProfile, ParabolaExactAtPointsAndForAnyQuadratic) {
  const float z[3] = {0.045f, 0.93f, 1.44f};
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> coef(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const double a = coef(rng), b = coef(rng), c = coef(rng);
    auto q = [&](double x) { return a + b * x + c * x * x; };
    const float u[3] = {float(q(z[0])), float(q(z[1])), float(q(z[2]))};
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(parabola_through(z, u, z[i]), u[i], 1e-6);
    // inside and outside [z1, z3] (extrapolated): the same quadratic, to float rounding
    for (double zq : {0.0, 0.3, 0.7, 1.2, 1.5, 1.8})
      EXPECT_NEAR(parabola_through(z, u, float(zq)), q(float(zq)), 2e-6) << "z = " << zq;
  }
}

TEST(InletProfile, RulesForOneTwoAndManyHeights) {
  const float h[5] = {0.1f, 0.4f, 0.8f, 1.0f, 1.2f};
  const float u[5] = {0.2f, 0.5f, 0.3f, 0.1f, 0.0f};
  EXPECT_FLOAT_EQ(section_profile(1, h, u, 1.3f), 0.2f);                 // constant
  EXPECT_NEAR(section_profile(2, h, u, 0.25f), 0.35, 1e-6);               // line
  EXPECT_NEAR(section_profile(2, h, u, 0.7f), 0.8, 1e-6);                 // extrapolated line
  EXPECT_NEAR(section_profile(5, h, u, 0.6f), 0.4, 1e-6);                 // piecewise linear
  EXPECT_NEAR(section_profile(5, h, u, 1.1f), 0.05, 1e-6);
  EXPECT_FLOAT_EQ(section_profile(5, h, u, 0.0f), 0.2f);                  // held below
  EXPECT_FLOAT_EQ(section_profile(5, h, u, 1.5f), 0.0f);                  // held above
  EXPECT_NEAR(section_profile(4, h, u, 0.9f), 0.2, 1e-6);
}

TEST(InletProfile, NearestSectionAndSurfaceClamp) {
  InletFrame f;
  f.n_sections = 3;
  f.n_heights = 1;
  f.x_sections[0] = -0.6f;
  f.x_sections[1] = -0.4f;
  f.x_sections[2] = -0.1f;
  for (int s = 0; s < 3; ++s) {
    f.zs[s] = 1.0f + 0.1f * s;
    f.u[s] = 0.1f * (s + 1);
  }
  EXPECT_EQ(nearest_section(f, -0.79f), 0);
  EXPECT_EQ(nearest_section(f, -0.45f), 1);
  EXPECT_EQ(nearest_section(f, -0.2f), 2);
  EXPECT_EQ(nearest_section(f, 0.3f), 2);
  EXPECT_NEAR(inlet_velocity(f, 1, 0.5f), 0.2, 1e-7);
}

namespace {

double linear_field(double x, double z) { return 1000.0 + 40.0 * x - 25.0 * z; }

ObcState inlet_state(double dp, float zs) {
  ObcState s;
  s.zone[0] = BufferZone{0.0, 1.0, 8 * dp};
  s.zone[1] = BufferZone{0.6, -1.0, 8 * dp};
  s.inlet.n_sections = 1;
  s.inlet.n_heights = 1;
  s.inlet.zs[0] = zs;
  s.inlet.u[0] = 0.1f;
  s.outlet_level = zs;
  s.current = ProfileTable{};
  s.det_min = 1e-3f;
  s.rho_min = 900.f;
  s.rho_max = 1100.f;
  return s;
}

}  // namespace

// Fluid on [0, 0.6] x [0, 0.3] (linear density field), an 8-layer inlet buffer on [-8 dp, 0]
// and an outlet buffer on [0.6, 0.6 + 8 dp]: the mirrored ghost nodes extrapolate the field
// to the buffer particles exactly (first order), unlike the Shepard value.
TEST(OpenBoundary, BufferExtrapolationReproducesLinearFieldExactly) {
  for (double jitter : {0.0, 0.2}) {
    test::TankGeometry g;
    g.length = 0.6;
    g.depth = 0.3;
    RunConfig cfg = test::tank_config(g);
    cfg.domain_xmin = -0.5;
    cfg.domain_xmax = 1.1;
    const double dp = g.dp;
    ParticleSet ps;
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-jitter * dp, jitter * dp);
    std::uint32_t id = 0;
    for (int j = 0; j < 15; ++j)
      for (int i = 0; i < 30; ++i) {
        const double x = (i + 0.5) * dp + u(rng), z = (j + 0.5) * dp + u(rng);
        ps.push_back(id++, kFluid, x, z, 0.f, 0.f, float(linear_field(x, z)));
      }
    std::vector<std::uint32_t> buf;
    for (int k = 0; k < 8; ++k)
      for (int j = 5; j < 10; ++j) {  // rows with full support of their ghost nodes
        buf.push_back(id);
        ps.push_back(id++, kInlet, -(k + 0.5) * dp, (j + 0.5) * dp, 0.f, 0.f, 1000.f);
        buf.push_back(id);
        ps.push_back(id++, kOutlet, 0.6 + (k + 0.5) * dp, (j + 0.5) * dp, 0.f, 0.f, 1000.f);
      }
    const auto ph = test::physics_of(cfg, EosMorris::make(1000, 20, 9.81), NoDensityDiffusion{});
    test::PhysicsFixture<decltype(ph)> f(cfg, ph, ps);
    const ObcState st = inlet_state(dp, 0.3f);
    for (std::uint32_t a : buf) {
      const int k = zone_of_type(f.ps.type[a]);
      const MdbcResult r = buffer_density_unclamped(a, k, st, f.view(), f.cells.view(), f.ph);
      ASSERT_EQ(r.mode, 2) << "particle " << a;
      const double exact = linear_field(f.ps.x[a], f.ps.z[a]);
      // float sums, offsets up to 16 dp: 5e-3 kg/m^3 (5e-6 relative)
      EXPECT_NEAR(r.rho, exact, 5e-3) << "buffer particle " << a << " jitter " << jitter;
      // the buffer particles themselves are not neighbours of the ghost nodes
      const double xg = buffer_ghost_x(st.zone[k], f.ps.x[a]);
      const MdbcSums sums = buffer_ghost_sums(xg, f.ps.z[a], f.view(), f.cells.view(), f.ph);
      EXPECT_GT(std::fabs(sums.b[0] / sums.a[0] - exact), 0.05);  // Shepard misses the gradient
      // Shepard fallback when the determinant limit is above any determinant
      ObcState big = st;
      big.det_min = 1e30f;
      const MdbcResult sh = buffer_density_unclamped(a, k, big, f.view(), f.cells.view(), f.ph);
      EXPECT_EQ(sh.mode, 1);
      EXPECT_FLOAT_EQ(sh.rho, sums.b[0] / sums.a[0]);
    }
  }
}

TEST(OpenBoundary, NoFluidNeighbourGivesHydrostaticAndClamp) {
  test::TankGeometry g;
  RunConfig cfg = test::tank_config(g);
  cfg.domain_xmin = -1.0;
  ParticleSet ps;
  ps.push_back(0, kInlet, -0.05, 0.1, 0.f, 0.f, 1000.f);
  ps.push_back(1, kFluid, 1.5, 0.1, 0.f, 0.f, 1000.f);  // far away
  const EosMorris eos = EosMorris::make(1000, 20, 9.81);
  const auto ph = test::physics_of(cfg, eos, NoDensityDiffusion{});
  test::PhysicsFixture<decltype(ph)> f(cfg, ph, ps);
  const ObcState st = inlet_state(g.dp, 0.5f);
  const MdbcResult r = buffer_density_unclamped(0, 0, st, f.view(), f.cells.view(), f.ph);
  EXPECT_EQ(r.mode, 0);
  EXPECT_NEAR(r.rho, 1000.0 + 1000.0 * 9.81 * 0.4 / 400.0, 1e-3);  // Morris, head 0.4 m
  EXPECT_FLOAT_EQ(clamp_density(2000.f, 900.f, 1100.f), 1100.f);
  EXPECT_FLOAT_EQ(clamp_density(10.f, 900.f, 1100.f), 900.f);
}

TEST(OpenBoundary, LifeCycleDecisions) {
  const double dp = 0.02, w = 8 * dp;
  const ObcState st = inlet_state(dp, 0.3f);  // inlet [-0.16, 0], outlet [0.6, 0.76], zs 0.3
  auto act = [&](std::uint8_t t, double x, double z) { return obc_classify_active(st, t, x, z); };
  auto ina = [&](std::uint8_t t, double x, double z) { return obc_classify_inactive(st, t, x, z); };
  EXPECT_EQ(act(kFluid, 0.3, 0.1).action, kObcKeep);
  EXPECT_EQ(act(kBoundary, -0.1, -0.01).action, kObcKeep);
  EXPECT_EQ(act(kInlet, -0.05, 0.1).action, kObcKeep);
  EXPECT_EQ(act(kInlet, 0.001, 0.1).action, kObcToFluid);   // crossed into the fluid
  EXPECT_EQ(act(kInlet, -w - 0.001, 0.1).action, kObcRemove);  // left the far side
  EXPECT_EQ(act(kInlet, -0.05, 0.31).action, kObcDeactivate);  // above the surface
  EXPECT_EQ(act(kFluid, -0.001, 0.1).action, kObcToBuffer);    // opposing flow at the inlet
  EXPECT_EQ(act(kFluid, -0.001, 0.1).zone, 0);
  EXPECT_EQ(act(kFluid, -0.001, 0.35).action, kObcRemove);     // above the surface
  EXPECT_EQ(act(kFluid, 0.601, 0.1).action, kObcToBuffer);     // following flow at the outlet
  EXPECT_EQ(act(kFluid, 0.601, 0.1).zone, 1);
  EXPECT_EQ(act(kOutlet, 0.599, 0.1).action, kObcToFluid);
  EXPECT_EQ(act(kOutlet, 0.6 + w + 0.001, 0.1).action, kObcRemove);
  EXPECT_EQ(ina(kInlet, 0.001, 0.35).action, kObcWrap);
  EXPECT_NEAR(obc_wrapped_x(st.zone[0], 0.001), 0.001 - w, 1e-12);
  EXPECT_NEAR(obc_wrapped_x(st.zone[0], -w - 0.002), -0.002, 1e-12);
  EXPECT_NEAR(obc_wrapped_x(st.zone[1], 0.6 + w + 0.003), 0.603, 1e-12);
  EXPECT_EQ(ina(kInlet, -0.05, 0.29).action, kObcActivate);
  EXPECT_EQ(ina(kInlet, -0.05, 0.35).action, kObcKeep);
  EXPECT_EQ(ina(kOutlet, 0.599, 0.35).action, kObcWrap);
}
