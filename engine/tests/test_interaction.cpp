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

// The packed neighbour records (ParticleView::pos / nb, filled by pack_neighbour as the CUDA
// backend's pack kernel fills them) hold the SoA values, and interact_fluid / interact_boundary_dbc give bit for bit the same
// result through them, on the host as on the device (CudaLoop.PackedGatherIsBitIdentical), under
// mDBC (with the wall guard's boundary neighbours) and DBC, at cell reach 1 and 4.
TEST(Interaction, PackedNeighbourRecordsGiveTheSameSums) {
  test::TankGeometry g;
  for (BoundaryKind bc : {BoundaryKind::mdbc, BoundaryKind::dbc}) {
    RunConfig c = test::tank_config(g, EosKind::morris, bc);
    ParticleSet ps = test::stirred_tank(c, g, 11, 0.3f);
    for (std::size_t i = 0; i < ps.size(); ++i)
      if (ps.type[i] != kFluid) ps.rho_dev[i] = 0.5f * static_cast<float>(i % 7);  // boundary densities
    std::vector<float> p(ps.size()), cs(ps.size());
    const auto eos = EosMorris::make(c.rho0, c.c0, c.gravity);
    for (std::size_t i = 0; i < ps.size(); ++i) {
      p[i] = eos.pressure_from_dev(ps.rho_dev[i]);
      cs[i] = eos.sound_speed_from_dev(ps.rho_dev[i]);
    }
    const ParticleView soa{ps.type.data(), ps.x.data(),   ps.z.data(), ps.vx.data(), ps.vz.data(),
                           ps.rho_dev.data(), p.data(), cs.data(),  ps.gx.data(), ps.gz.data()};
    std::vector<NeighbourPos> pos(ps.size());
    std::vector<NeighbourState> nb(ps.size());
    for (std::uint32_t i = 0; i < ps.size(); ++i) pack_neighbour(soa, i, pos.data(), nb.data());
    ParticleView packed = soa;
    packed.pos = pos.data();
    packed.nb = nb.data();
    for (int reach : {1, 4}) {
      CellList cells;
      cells.configure_support(c.domain_xmin, c.domain_xmax, c.domain_zmin, c.domain_zmax, 2.0 * c.h, reach);
      cells.build(ps.x.data(), ps.z.data(), ps.size());
      const CellGridView G = cells.view();
      std::size_t pairs = 0, boundary_checked = 0;
      auto same = [&](const auto& ph) {
        for (std::uint32_t a = 0; a < ps.size(); ++a) {
          InteractionResult r1, r2;
          if (ps.type[a] == kFluid) {
            r1 = interact_fluid(a, soa, G, ph);
            r2 = interact_fluid(a, packed, G, ph);
          } else {
            r1 = interact_boundary_dbc(a, soa, G, ph);
            r2 = interact_boundary_dbc(a, packed, G, ph);
            ++boundary_checked;
          }
          ASSERT_EQ(r1.ax, r2.ax) << a;
          ASSERT_EQ(r1.az, r2.az) << a;
          ASSERT_EQ(r1.drho, r2.drho) << a;
          ASSERT_EQ(r1.mu_max, r2.mu_max) << a;
          ASSERT_EQ(r1.pairs, r2.pairs) << a;
          pairs += r1.pairs;
        }
      };
      if (bc == BoundaryKind::mdbc)
        same(make_physics<EosMorris, FourtakasDiffusion, BoundaryKind::mdbc>(c, eos, FourtakasDiffusion::make(c.delta, c.h)));
      else
        same(make_physics<EosMorris, FourtakasDiffusion, BoundaryKind::dbc>(c, eos, FourtakasDiffusion::make(c.delta, c.h)));
      EXPECT_GT(pairs, 20u * ps.size());  // the sums are not empty
      EXPECT_GT(boundary_checked, 100u);
    }
  }
}
