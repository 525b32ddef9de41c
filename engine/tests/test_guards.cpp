// Instability detection: NaN, density range, domain box, dt collapse name the particle.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "backend/cpu/solver_cpu.h"
#include "physics/guards.h"
#include "test_util.h"

using namespace wcf;

namespace {

RunConfig lone_config() {
  test::TankGeometry g;
  RunConfig c = test::tank_config(g);
  c.domain_xmin = -1;
  c.domain_xmax = 1;
  c.domain_zmin = -1;
  c.domain_zmax = 1;
  return c;
}

}  // namespace

TEST(Guards, CheckParticleClassifiesFaults) {
  const GuardLimits lim{-1, 1, -1, 1, -100.f, 100.f};  // rho0 = 1000: [900, 1100]
  const float nan = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(check_particle(lim, kFluid, 0, 0, 0, 0, 0), Fault::none);
  EXPECT_EQ(check_particle(lim, kFluid, 0, 0, nan, 0, 0), Fault::not_finite);
  EXPECT_EQ(check_particle(lim, kFluid, 0, std::numeric_limits<double>::infinity(), 0, 0, 0),
            Fault::not_finite);
  EXPECT_EQ(check_particle(lim, kFluid, 0, 0, 0, 0, 200), Fault::density_range);
  EXPECT_EQ(check_particle(lim, kInlet, 0, 0, 0, 0, -150), Fault::density_range);
  EXPECT_EQ(check_particle(lim, kOutlet, 1.5, 0, 0, 0, 0), Fault::left_domain);
  // fixed boundary particles: only NaN counts (they do not move; DBC density may be high)
  EXPECT_EQ(check_particle(lim, kBoundary, 5, 5, 0, 0, 200), Fault::none);
  EXPECT_EQ(check_particle(lim, kBoundary, 0, 0, 0, 0, nan), Fault::not_finite);
}

TEST(Guards, NanVelocityIsReportedWithParticleId) {
  ParticleSet ps;
  ps.push_back(11, kFluid, 0.0, 0.0, 0.f, 0.f, 0.f);
  ps.push_back(42, kFluid, 0.5, 0.5, std::numeric_limits<float>::quiet_NaN(), 0.f, 0.f);
  auto s = make_cpu_solver(lone_config(), ps);
  const StepReport r = s->step(1.0);
  ASSERT_TRUE(r.failed);
  EXPECT_EQ(r.instability.fault, Fault::not_finite);
  EXPECT_EQ(r.instability.id, 42u);
  EXPECT_EQ(r.instability.step, 1u);
  EXPECT_NE(r.instability.describe().find("particle id 42 (type 0)"), std::string::npos);
}

TEST(Guards, DtCollapseIsReported) {
  RunConfig c = lone_config();
  c.gravity = 1e12;  // sqrt(h/g) far below 1e-3 CFL h/c0
  ParticleSet ps;
  ps.push_back(5, kFluid, 0.0, 0.0, 0.f, 0.f, 0.f);
  auto s = make_cpu_solver(c, ps);
  const StepReport r = s->step(1.0);
  ASSERT_TRUE(r.failed);
  EXPECT_EQ(r.instability.fault, Fault::dt_collapse);
  EXPECT_EQ(r.instability.id, 5u);
  EXPECT_LT(r.instability.dt, kDtCollapseFraction * c.cfl * c.h / c.c0);
  EXPECT_EQ(s->step_count(), 0u);  // the state was not advanced
}

TEST(Guards, ParticleLeavingTheBoxIsReported) {
  ParticleSet ps;
  ps.push_back(9, kFluid, 0.0, 0.99, 0.f, 20.f, 0.f);
  auto s = make_cpu_solver(lone_config(), ps);
  StepReport r;
  for (int i = 0; i < 100 && !r.failed; ++i) r = s->step(1.0);
  ASSERT_TRUE(r.failed);
  EXPECT_EQ(r.instability.fault, Fault::left_domain);
  EXPECT_EQ(r.instability.id, 9u);
  EXPECT_GT(r.instability.z, 1.0);
  EXPECT_NEAR(r.instability.t, s->time(), 0.0);
}
