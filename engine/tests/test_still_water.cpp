// Whole-engine check on a still-water tank (2 m x 0.5 m, dp = 0.02, 5 boundary layers):
// a hydrostatic state must stay at rest and keep the hydrostatic bed pressure.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "backend/cpu/solver_cpu.h"
#include "test_util.h"

using namespace wcf;

namespace {

struct StillWaterResult {
  double max_speed = 0;
  double bed_pressure = 0;  // mean p of the lowest fluid layer, 0.5 < x < 1.5
  double bed_z = 0;         // mean z of that layer
  double t = 0;
  std::uint64_t steps = 0;
};

StillWaterResult run_still_water(EosKind eos, BoundaryKind bc, double t_end) {
  test::TankGeometry g;
  const RunConfig c = test::tank_config(g, eos, bc, DiffusionKind::fourtakas);
  auto solver = make_cpu_solver(c, test::still_water_tank(c, g));
  const auto t0 = std::chrono::steady_clock::now();
  StillWaterResult res;
  std::uint64_t pairs = 0;
  while (solver->time() < t_end) {
    const StepReport r = solver->step(t_end - solver->time());
    if (r.failed) {
      ADD_FAILURE() << r.instability.describe();
      return res;
    }
    pairs += r.pairs;
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const ParticleSet& ps = solver->particles();
  std::vector<float> p;
  solver->pressure(p);
  double psum = 0, zsum = 0;
  int np = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.type[i] != kFluid) continue;
    res.max_speed = std::max(res.max_speed, double(std::hypot(ps.vx[i], ps.vz[i])));
    if (ps.z[i] < g.dp && ps.x[i] > 0.5 && ps.x[i] < 1.5) {
      psum += p[i];
      zsum += ps.z[i];
      ++np;
    }
  }
  res.bed_pressure = np ? psum / np : 0;
  res.bed_z = np ? zsum / np : 0;
  res.t = solver->time();
  res.steps = solver->step_count();
  std::printf("[still water] eos %d bc %d: t = %.3f s, %llu steps, max|v| = %.4f m/s, bed p = "
              "%.1f Pa at z = %.4f m, %.3e interactions/s (%.2f s wall)\n",
              int(eos), int(bc), res.t, static_cast<unsigned long long>(res.steps), res.max_speed,
              res.bed_pressure, res.bed_z, pairs / wall, wall);
  return res;
}

void expect_at_rest(const StillWaterResult& r, double t_end, double p_tol) {
  const double g = 9.81, d = 0.5, rho0 = 1000;
  EXPECT_NEAR(r.t, t_end, 1e-9);
  EXPECT_LT(r.max_speed, 0.05 * std::sqrt(g * d));  // a few cm/s at most
  const double p_expected = rho0 * g * (d - r.bed_z);  // hydrostatic at the layer's height
  EXPECT_NEAR(r.bed_pressure, p_expected, p_tol * p_expected);
}

}  // namespace

TEST(StillWater, MdbcMorrisStaysAtRest) {
  const double t_end = 0.4;
  expect_at_rest(run_still_water(EosKind::morris, BoundaryKind::mdbc, t_end), t_end, 0.03);
}

TEST(StillWater, DbcMorrisStaysAtRest) {
  const double t_end = 0.2;
  expect_at_rest(run_still_water(EosKind::morris, BoundaryKind::dbc, t_end), t_end, 0.05);
}

TEST(StillWater, MdbcTaitStaysAtRest) {
  const double t_end = 0.2;
  expect_at_rest(run_still_water(EosKind::tait, BoundaryKind::mdbc, t_end), t_end, 0.03);
}
