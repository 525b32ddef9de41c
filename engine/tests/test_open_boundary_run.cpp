// A short uniform-current flume run on the CPU backend (open inlet and outlet buffers):
// buffer refilling keeps each buffer's count within one layer, the fluid count is steady,
// the inflow equals rho U d t, the bookkeeping closes, and nothing goes NaN; and the outlet's
// level strip is where run.conf puts it; the inlet buffer's vz follows its run.conf rule and,
// under continuity, moves the inactive particles' rows with the active ones.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "backend/cpu/solver_cpu.h"
#include "physics/absorbing_boundary.h"
#include "test_util.h"

using namespace wcf;

namespace {

struct Flume {
  RunConfig cfg;
  ParticleSet ps;
  OpenBoundaryInputs obc;
  int nz = 0;  // particle rows over the depth
};

// Fluid [0, L] x [0, d] (L = 1 m unless given) with vx = U, inlet/outlet buffers of 8 layers (written up to the depth
// when `write_buffers`, else created by the solver), bed of 5 layers under everything.
Flume make_flume(double U, bool write_buffers, double length = 1.0) {
  Flume f;
  test::TankGeometry g;
  g.length = length;
  g.depth = 0.3;
  g.dp = 0.025;
  RunConfig& c = f.cfg;
  c = test::tank_config(g);
  const double dp = g.dp, d = g.depth;
  const int nb = 8;
  test::open_flume(c, g, nb);
  c.threads = 2;
  f.nz = static_cast<int>(std::lround(d / dp));
  std::uint32_t id = 0;
  test::open_flume_lattice(f.ps, id, c, g, U, 5);
  if (write_buffers)
    for (int j = 0; j < f.nz; ++j)
      for (int k = 0; k < nb; ++k) {
        const double z = (j + 0.5) * dp;
        f.ps.push_back(id++, kInlet, -(k + 0.5) * dp, z, float(U), 0.f, test::hydrostatic_dev(c, z));
        f.ps.push_back(id++, kOutlet, g.length + (k + 0.5) * dp, z, float(U), 0.f,
                       test::hydrostatic_dev(c, z));
      }
  // inlet series: one section, one height, still surface; current: uniform U
  InletSeries& s = f.obc.inlet;
  s.still_water_level = d;
  s.n_sections = 1;
  s.n_heights = 1;
  s.n_rows = 2;
  s.t_end = 10;
  s.x_sections = {-0.5 * nb * dp};
  s.heights = {0.5 * d};
  s.t = {0.0, 10.0};
  s.zs = {float(d), float(d)};
  s.u = {float(U), float(U)};
  f.obc.has_inlet = true;
  f.obc.current.z = {0.f, float(d)};
  f.obc.current.u = {float(U), float(U)};
  f.obc.has_current = true;
  return f;
}

struct RunStats {
  std::size_t n0_fluid = 0, n0_inlet = 0, n0_outlet = 0;
};

void run_and_check(double U, bool write_buffers, double t_end) {
  Flume f = make_flume(U, write_buffers);
  const std::size_t n_file = f.ps.size();
  auto solver = make_cpu_solver(f.cfg, f.ps, f.obc);
  const std::size_t layer = f.nz;  // particles per buffer layer below the surface
  const auto c0 = solver->particles().count_by_type();
  EXPECT_EQ(c0[kInlet], 8 * layer);
  EXPECT_EQ(c0[kOutlet], 8 * layer);
  const double m = f.cfg.mass_fluid;
  const double rho_ud = f.cfg.rho0 * std::fabs(U) * f.cfg.still_water_level;
  double next_check = 0.05;
  while (solver->time() < t_end) {
    const StepReport r = solver->step(t_end - solver->time());
    ASSERT_FALSE(r.failed) << r.instability.describe();
    if (solver->time() < next_check) continue;
    next_check += 0.05;
    const auto c = solver->particles().count_by_type();
    const OpenBoundaryCounters oc = solver->open_boundary_counters();
    // refilling: each buffer keeps its count within one layer
    EXPECT_LE(std::abs(long(c[kInlet]) - long(c0[kInlet])), long(layer)) << "t = " << solver->time();
    EXPECT_LE(std::abs(long(c[kOutlet]) - long(c0[kOutlet])), long(layer)) << "t = " << solver->time();
    // fluid count steady within 3 %
    EXPECT_NEAR(double(c[kFluid]), double(c0[kFluid]), 0.03 * c0[kFluid]) << "t = " << solver->time();
    // bookkeeping: particles held = file + created - removed; fluid mass balance exact
    EXPECT_EQ(solver->particles().size() + oc.n_inactive, n_file + solver->created() - solver->removed());
    const double in = oc.mass_in[0] + oc.mass_in[1], out = oc.mass_out[0] + oc.mass_out[1];
    EXPECT_NEAR(c[kFluid] * m, c0[kFluid] * m + in - out, 1e-6);
    // inflow through the upstream end = rho |U| d t within one layer of particles
    const double upstream_in = U > 0 ? oc.mass_in[0] : oc.mass_in[1];
    EXPECT_NEAR(upstream_in, rho_ud * solver->time(), layer * m * 1.01) << "t = " << solver->time();
    const double downstream_out = U > 0 ? oc.mass_out[1] : oc.mass_out[0];
    EXPECT_NEAR(downstream_out, rho_ud * solver->time(), 2.0 * layer * m) << "t = " << solver->time();
  }
  // no NaN anywhere and the fluid still carries the current (within 10 %)
  const ParticleSet& ps = solver->particles();
  double su = 0;
  std::size_t nf = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    ASSERT_TRUE(std::isfinite(ps.vx[i]) && std::isfinite(ps.vz[i]) && std::isfinite(ps.rho_dev[i]));
    if (ps.type[i] == kFluid) {
      su += ps.vx[i];
      ++nf;
    }
  }
  EXPECT_NEAR(su / nf, U, 0.1 * std::fabs(U));
  EXPECT_GT(solver->created(), 0u);
  EXPECT_GT(solver->removed(), 0u);
}

// Column height of a strip (physics/absorbing_boundary.h), summed here from the particles.
double strip_height(const ParticleSet& ps, const AbsorbingStrip& st, double dp) {
  double w = 0;
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.type[i] == kFluid) w += strip_weight(st, ps.x[i]);
  return strip_column_height(w, dp);
}

}  // namespace

// The outlet's strip where run.conf puts it (outlet_strip_end ahead of the outlet): the level the
// solver reports for the outlet is the one of [x_e - Ws, x_e], here 0.7-1.0 m of a 2-m still
// flume fed at 0.02 m/s by its inlet, not the one next to the outlet.
// A 2-m still flume whose absorbing outlet measures its level on [0.7, 1.0] m, ahead of it, with
// no low pass (eta_filtered = eta_raw).
static Flume flume_with_outlet_strip_ahead() {
  Flume f = make_flume(0.0, false, 2.0);
  RunConfig& c = f.cfg;
  c.outlet_absorption = true;
  c.absorption_strip = 0.3;  // 12 dp
  c.outlet_strip_end = 1.0;
  c.absorption_tau = 0.05;
  c.outlet_absorption_tau = 0.0;
  return f;
}

TEST(OpenBoundaryRun, OutletLevelIsMeasuredOnTheStripRunConfNames) {
  Flume f = flume_with_outlet_strip_ahead();
  f.obc.inlet.u = {0.02f, 0.02f};
  const RunConfig& c = f.cfg;
  auto solver = make_cpu_solver(c, f.ps, f.obc);
  const AbsorbingStrip ahead{1.0, -1.0, 0.3}, next_to_outlet{2.0, -1.0, 0.3};
  const double h0 = strip_height(solver->particles(), ahead, c.dp);
  const double h0_out = strip_height(solver->particles(), next_to_outlet, c.dp);
  double max_diff = 0, max_level = 0;
  while (solver->time() < 1.0) {
    const StepReport r = solver->step(1.0 - solver->time());
    ASSERT_FALSE(r.failed) << r.instability.describe();
    // the counters hold the level measured before this step, on the particles the step began with:
    // compare at the next step's start, i.e. measure now and check after the next step
    const double level = strip_height(solver->particles(), ahead, c.dp) - h0;
    const StepReport r2 = solver->step(1.0 - solver->time());
    ASSERT_FALSE(r2.failed);
    const OpenBoundaryCounters oc = solver->open_boundary_counters();
    max_diff = std::max(max_diff, std::fabs(oc.eta_raw[1] - level));
    max_level = std::max(max_level, std::fabs(level));
    EXPECT_EQ(oc.eta_filtered[1], oc.eta_raw[1]);
  }
  EXPECT_GT(max_level, 5e-4);      // the inlet's flow raised the strip
  EXPECT_LT(max_diff, 1e-3 * max_level + 1e-12) << "outlet level != the strip [0.7, 1.0] m";
  const double out_level = strip_height(solver->particles(), next_to_outlet, c.dp) - h0_out;
  EXPECT_GT(std::fabs(out_level - solver->open_boundary_counters().eta_raw[1]), 1e-4);
}

// The flume starts at rest, at the still level, whatever the theory says over the strip at t = 0:
// a theory target 2 cm above the still level over an outlet strip ahead of the outlet is a
// mismatch of -2 cm from the first step (the earlier reference, the target's own value at t = 0,
// read 0 here and biased the level by the theory's t = 0 value for the whole run).
TEST(OpenBoundaryRun, StripLevelIsReferredToTheStillLevelNotTheTheoryAtTimeZero) {
  Flume f = flume_with_outlet_strip_ahead();
  InletSeries& s = f.obc.inlet;
  const double d = s.still_water_level, up = 0.02;
  s.strip_width = 0.3;
  s.zs_strip = {float(d), float(d)};
  s.outlet_strip_end = 1.0;
  s.zs_outlet_strip = {float(d + up), float(d + up)};
  auto solver = make_cpu_solver(f.cfg, f.ps, f.obc);
  const StepReport r = solver->step(1.0);
  ASSERT_FALSE(r.failed) << r.instability.describe();
  const OpenBoundaryCounters oc = solver->open_boundary_counters();
  EXPECT_NEAR(oc.eta_raw[1], -up, 1e-6) << "the strip's level against a target 2 cm up, at rest";
  EXPECT_LT(oc.du[1], 0.0);  // at rest and below the target: the outlet lets fluid in
}

// A flume whose steady inlet series has two sections with u falling (b < 0) or rising along x,
// u = U + b x, so du/dx = b and continuity gives w = -b z in the inlet buffer.
static Flume sloped_inlet_flume(double U, double b, bool continuity) {
  Flume f = make_flume(U, false);
  f.cfg.inlet_w_continuity = continuity;
  InletSeries& s = f.obc.inlet;
  s.n_sections = 2;
  s.x_sections = {-0.15, -0.05};
  s.zs = {s.zs[0], s.zs[0], s.zs[1], s.zs[1]};
  s.u = {float(U + b * s.x_sections[0]), float(U + b * s.x_sections[1]),
         float(U + b * s.x_sections[0]), float(U + b * s.x_sections[1])};
  return f;
}

// inlet_vertical_velocity on sloped_inlet_flume: with "continuity" every active inlet buffer
// particle carries w = -b z after each step (its z then moves with it); with "zero" (the
// paper's) exactly 0.
TEST(OpenBoundaryRun, InletBufferVerticalVelocityFollowsItsRule) {
  const double U = 0.1, b = -0.05;
  for (bool continuity : {false, true}) {
    Flume f = sloped_inlet_flume(U, b, continuity);
    auto solver = make_cpu_solver(f.cfg, f.ps, f.obc);
    double max_err = 0, max_w = 0;
    std::size_t seen = 0;
    for (int i = 0; i < 40; ++i) {
      const StepReport r = solver->step(1.0);
      ASSERT_FALSE(r.failed) << r.instability.describe();
      const ParticleSet& ps = solver->particles();
      for (std::size_t a = 0; a < ps.size(); ++a) {
        if (ps.type[a] != kInlet) continue;
        const double expect = continuity ? -b * ps.z[a] : 0.0;
        max_err = std::max(max_err, std::fabs(ps.vz[a] - expect));
        max_w = std::max(max_w, std::fabs(double(ps.vz[a])));
        ++seen;
      }
    }
    EXPECT_GT(seen, 40u * 8u * 10u);
    if (continuity) {
      EXPECT_GT(max_w, 0.5 * -b * f.cfg.still_water_level);  // up to -b d near the surface
      EXPECT_LT(max_err, 1e-5) << "w = -b z";
    } else {
      EXPECT_EQ(max_w, 0.0);
    }
  }
}

// Under continuity the inactive inlet particles (above the surface) move with w as the active
// ones do, so a row that crosses the surface keeps rising with the rows below it. A steady
// stretching flow (sloped_inlet_flume), w = -b z with b = -2 1/s, lifts every row through the
// still surface within 0.1 s: no two inlet particles, active or inactive, come closer than the
// lattice rule's 0.75 dp. Left where they were deactivated, the rows piled up just above the
// surface, dt w (~1e-4 m) apart.
TEST(OpenBoundaryRun, InletRowsRiseThroughTheSurfaceWithoutPilingUp) {
  Flume f = sloped_inlet_flume(0.1, -2.0, true);
  auto solver = make_cpu_solver(f.cfg, f.ps, f.obc);
  const double dp = f.cfg.dp, d = f.cfg.still_water_level;
  while (solver->time() < 0.1) {
    const StepReport r = solver->step(0.1 - solver->time());
    ASSERT_FALSE(r.failed) << r.instability.describe();
  }
  SolverState st;
  solver->save(st);
  std::vector<std::pair<double, double>> inlet;  // (x, z) of every inlet particle
  std::size_t above = 0;
  for (const ParticleSet* set : {&st.active, &st.inactive})
    for (std::size_t a = 0; a < set->size(); ++a)
      if (set->type[a] == kInlet) {
        inlet.emplace_back(set->x[a], set->z[a]);
        if (set == &st.inactive && set->z[a] > d + 2.0 * dp) ++above;
      }
  EXPECT_GT(above, 8u) << "rows carried at least two rows' spacing above the surface";
  double closest = 1e9;
  for (std::size_t i = 0; i < inlet.size(); ++i)
    for (std::size_t j = i + 1; j < inlet.size(); ++j)
      closest = std::min(closest, std::hypot(inlet[i].first - inlet[j].first,
                                             inlet[i].second - inlet[j].second));
  EXPECT_GT(closest, 0.75 * dp) << inlet.size() << " inlet particles";
}

// 0.25 m/s over 0.4 s: 4 layers cross each interface.
TEST(OpenBoundaryRun, FollowingCurrentKeepsCountsSteady) { run_and_check(0.25, true, 0.4); }

// Opposing current: the fluid flows out through the inlet and in through the outlet; the
// solver builds the buffers itself (no buffer particles in the file).
TEST(OpenBoundaryRun, OpposingCurrentWithSolverBuiltBuffers) { run_and_check(-0.25, false, 0.4); }
