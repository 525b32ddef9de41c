// Time integration: the symplectic step is exact for constant acceleration; CFL formula.
#include <gtest/gtest.h>

#include <cmath>

#include "backend/cpu/solver_cpu.h"
#include "physics/symplectic.h"
#include "physics/timestep.h"
#include "test_util.h"

using namespace wcf;

// A single free fluid particle under gravity (no neighbours): z(t) = z0 + v0 t - g t^2/2,
// x(t) = x0 + u0 t, density unchanged, dt = CFL min(sqrt(h/g), h/c0).
TEST(Timestep, FreeParticleFollowsParabolaExactly) {
  test::TankGeometry g;
  RunConfig c = test::tank_config(g);
  c.domain_zmin = -50;
  c.domain_zmax = 10;
  c.domain_xmin = -1;
  c.domain_xmax = 10;
  ParticleSet ps;
  const double x0 = 0.3, z0 = 1.0;
  const float u0 = 0.5f, w0 = 2.0f;
  ps.push_back(7, kFluid, x0, z0, u0, w0, 0.f);
  auto solver = make_cpu_solver(c, ps);
  const double dt_expected = c.cfl * std::min(std::sqrt(c.h / c.gravity), c.h / c.c0);
  for (int s = 0; s < 300; ++s) {
    const StepReport r = solver->step(1e9);
    ASSERT_FALSE(r.failed) << r.instability.describe();
    EXPECT_NEAR(r.dt, dt_expected, 1e-6 * dt_expected);
    EXPECT_EQ(r.pairs, 0u);
  }
  const double t = solver->time();
  const ParticleSet& p = solver->particles();
  const double z_exact = z0 + w0 * t - 0.5 * c.gravity * t * t;
  // velocities are float: allow float rounding of v accumulated over the steps
  EXPECT_NEAR(p.z[0], z_exact, 1e-5);
  EXPECT_NEAR(p.x[0], x0 + u0 * t, 1e-6);
  EXPECT_NEAR(p.vz[0], w0 - c.gravity * t, 1e-4);
  EXPECT_EQ(p.rho_dev[0], 0.f);
  EXPECT_EQ(p.id[0], 7u);
}

TEST(Timestep, PredictorCorrectorFormulas) {
  // density carried as rho - rho0 (rho0 = 1000, rho^n = 1001)
  const KinematicState s0{1.0, 2.0, 0.5f, -1.0f, 1.f};
  const double dt = 0.01;
  const KinematicState h = symplectic_predictor(s0, 2.f, -9.81f, 50.f, dt);
  EXPECT_DOUBLE_EQ(h.x, 1.0 + 0.005 * 0.5);
  EXPECT_NEAR(h.vz, -1.0 - 0.005 * 9.81, 1e-6);
  EXPECT_NEAR(h.rho_dev, 1.25, 1e-6);
  const KinematicState n = symplectic_corrector(s0, 2.f, -9.81f, 50.f, 1000.f, h.rho_dev, dt);
  const double eps = -(50.0 / (1000.0 + h.rho_dev)) * dt;
  EXPECT_NEAR(n.rho_dev, 1001.0 * (2 - eps) / (2 + eps) - 1000.0, 1e-5);
  EXPECT_NEAR(n.vx, 0.5 + 0.02, 1e-6);
  EXPECT_NEAR(n.x, 1.0 + 0.5 * dt * (0.5 + 0.52), 1e-9);
}

TEST(Timestep, CflFormula) {
  TimestepTerms t;
  t.acc_max = 100.0;
  t.mu_max = 2.0;
  t.c_max = 20.0;
  const double h = 0.04;
  EXPECT_NEAR(cfl_timestep(0.2, h, t), 0.2 * std::min(std::sqrt(h / 100.0), h / 22.0), 1e-15);
  t.acc_max = 1e6;  // force-limited
  EXPECT_NEAR(cfl_timestep(0.2, h, t), 0.2 * std::sqrt(h / 1e6), 1e-15);
  t.acc_max = 0.0;  // no force: acoustic limit only
  EXPECT_NEAR(cfl_timestep(0.2, h, t), 0.2 * h / 22.0, 1e-15);
}
