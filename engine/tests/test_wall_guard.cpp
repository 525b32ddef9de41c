// The wall guard (physics/wall_guard.h): a fluid particle inside an mDBC wall is pushed back out
// by a critically damped spring; outside the wall nothing changes.
#include <gtest/gtest.h>

#include <cmath>

#include "backend/cpu/solver_cpu.h"
#include "physics/wall_guard.h"
#include "physics_fixture.h"
#include "test_util.h"

using namespace wcf;

namespace {

constexpr float kDp = 0.02f;

// The still tank of these tests: 0.4 m x 0.2 m, dp 0.02, c0 = 14 m/s.
test::TankGeometry small_tank_geometry() {
  test::TankGeometry g;
  g.length = 0.4;
  g.depth = 0.2;
  return g;
}

RunConfig small_tank_config() { return test::tank_config(small_tank_geometry()); }

ParticleSet small_tank(const RunConfig& cfg) {
  return test::still_water_tank(cfg, small_tank_geometry());
}

// Index of the bottom-row fluid particle at x.
std::uint32_t bottom_fluid_at(const ParticleSet& ps, double x) {
  for (std::uint32_t i = 0; i < ps.size(); ++i)
    if (ps.type[i] == kFluid && std::fabs(ps.x[i] - x) < 1e-9 && ps.z[i] < kDp) return i;
  ADD_FAILURE() << "no bottom-row fluid particle at x = " << x;
  return 0;
}

}  // namespace

TEST(WallGuard, SurfaceDistanceFromAnyLayerOfAFlatBed) {
  // bed surface z = 0; boundary particle of layer k at z = -(k + 1/2) dp, ghost 2 (k + 1/2) dp up
  for (int k = 0; k < 4; ++k) {
    const float zb = -(k + 0.5f) * kDp;
    for (float z : {0.5f * kDp, 0.f, -0.3f * kDp, -1.2f * kDp}) {
      float s = 0, nx = 0, nz = 0;
      ASSERT_TRUE(wall_surface_distance(0.4f * kDp, z - zb, 0.f, -2.f * zb, s, nx, nz));
      EXPECT_NEAR(s, z, 1e-6f) << "layer " << k;
      EXPECT_FLOAT_EQ(nx, 0.f);
      EXPECT_FLOAT_EQ(nz, 1.f);
    }
  }
  // a side wall behind x = 0 (ghost pointing +x) and a DBC particle (no ghost)
  float s = 0, nx = 0, nz = 0;
  ASSERT_TRUE(wall_surface_distance(0.2f * kDp, 0.f, 3.f * kDp, 0.f, s, nx, nz));  // x_b = -1.5 dp
  EXPECT_NEAR(s, -1.3f * kDp, 1e-6f);
  EXPECT_FLOAT_EQ(nx, 1.f);
  EXPECT_FALSE(wall_surface_distance(0.f, 0.f, 0.f, 0.f, s, nx, nz));
}

TEST(WallGuard, CriticallyDampedSpringInsideNothingOutside) {
  const float k = 4.0e5f, zb = -0.5f * kDp, gz = kDp;
  float ax = 0, az = 0;
  wall_guard_accel(0.f, 0.01f * kDp - zb, 0.f, gz, 0.f, -3.f, k, ax, az);  // above the surface
  EXPECT_EQ(ax, 0.f);
  EXPECT_EQ(az, 0.f);
  const float s = -0.25f * kDp, vz = -0.4f, vx = 0.7f;
  wall_guard_accel(0.1f * kDp, s - zb, 0.f, gz, vx, vz, k, ax, az);
  EXPECT_EQ(ax, 0.f);  // along the normal only
  EXPECT_NEAR(az, -(k * s + 2.f * std::sqrt(k) * vz), 1e-3f * std::fabs(az));
  EXPECT_GT(az, 0.f);
  float bx = 0, bz = 0;
  wall_guard_accel(0.f, s - zb, 0.f, gz, 0.f, vz, 0.f, bx, bz);  // kappa = 0: off
  wall_guard_accel(0.f, s - zb, 0.f, 0.f, 0.f, vz, k, bx, bz);   // DBC: no ghost, off
  EXPECT_EQ(bx, 0.f);
  EXPECT_EQ(bz, 0.f);
}

// interact_fluid applies the guard of the boundary neighbours within the guard radius: on a
// particle pushed 0.3 dp into the bed of a still tank straight above a boundary column (one
// boundary particle within 0.75 dp) the difference between kappa = 0.1 and 0 is K (-s) n exactly.
TEST(WallGuard, InteractionAddsTheGuardOfCloseBoundaryParticles) {
  const RunConfig cfg = small_tank_config();
  ParticleSet ps = small_tank(cfg);
  const std::uint32_t a = bottom_fluid_at(ps, 0.21);  // moved to z = -0.3 dp
  ps.z[a] = -0.3 * kDp;
  ps.vz[a] = 0.f;
  auto on = test::PhysicsFixture(cfg, test::physics_of(cfg, EosMorris::make(1000, cfg.c0, 9.81),
                                                       NoDensityDiffusion{}), ps);
  RunConfig off_cfg = cfg;
  off_cfg.wall_guard = 0.0;
  auto off = test::PhysicsFixture(
      off_cfg, test::physics_of(off_cfg, EosMorris::make(1000, cfg.c0, 9.81), NoDensityDiffusion{}), ps);
  const InteractionResult r_on = on.fluid(a), r_off = off.fluid(a);
  const double k = 0.1 * cfg.c0 * cfg.c0 / (kDp * kDp);
  EXPECT_NEAR(r_on.az - r_off.az, k * 0.3 * kDp, 1e-4 * k * kDp);
  EXPECT_NEAR(r_on.ax - r_off.ax, 0.0, 1e-6 * k * kDp);
  // a particle in the fluid feels no guard at all
  const std::uint32_t b = a + 1;
  EXPECT_EQ(on.fluid(b).az, off.fluid(b).az);
}

// Whole engine: a fluid particle of a still tank (c0 = 14 m/s) driven into the bed at 1 or 2 m/s,
// starting at the bed surface between two boundary columns. Without the guard (kappa = 0) it goes
// in: at 1 m/s it is 0.66 dp below the surface after 0.1 s, at 2 m/s it reaches 4 dp and the run
// stops (density out of range), the failure the guard prevents; with the guard it is back above
// the surface after 0.1 s and the run goes on.
namespace {

struct Intrusion {
  double victim_z = 0;  // where the particle is at the end (or at the failure)
  double zmin = 0;      // lowest fluid particle then
  bool failed = false;
};

Intrusion drive_into_bed(double kappa, float vz0) {
  RunConfig cfg = small_tank_config();
  cfg.wall_guard = kappa;
  ParticleSet ps = small_tank(cfg);
  const std::uint32_t a = bottom_fluid_at(ps, 0.21);
  ps.x[a] = 0.20;  // between two boundary columns, at the bed surface
  ps.z[a] = 0.0;
  ps.vz[a] = vz0;
  const std::uint32_t victim = ps.id[a];
  auto solver = make_cpu_solver(cfg, ps);
  Intrusion res;
  const double t_end = 0.1;
  while (solver->time() < t_end && !res.failed)
    res.failed = solver->step(t_end - solver->time()).failed;
  const ParticleSet& out = solver->particles();
  res.zmin = 1e9;
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (out.type[i] != kFluid) continue;
    res.zmin = std::min(res.zmin, out.z[i]);
    if (out.id[i] == victim) res.victim_z = out.z[i];
  }
  return res;
}

}  // namespace

TEST(WallGuard, FluidDrivenIntoTheBedComesBackOut) {
  for (float v : {-1.f, -2.f}) {
    const Intrusion on = drive_into_bed(0.1, v), off = drive_into_bed(0.0, v);
    EXPECT_FALSE(on.failed) << "v = " << v;
    EXPECT_GT(on.victim_z, 0.0) << "v = " << v << ": with the guard it is back above the surface";
    EXPECT_GT(on.zmin, -0.1 * kDp) << "v = " << v << ": no fluid left inside the bed";
    // without it the particle is inside the bed (else this test would show nothing)
    EXPECT_LT(off.victim_z, -0.3 * kDp) << "v = " << v;
    if (v < -1.5f) EXPECT_TRUE(off.failed) << "at 2 m/s the unguarded run fails";
  }
}
