// mDBC (English et al. 2022): the first-order corrected ghost-node interpolation reproduces a
// linear density field exactly at the boundary particle; fallbacks.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>

#include "backend/cpu/solver_cpu.h"
#include "physics/mdbc.h"
#include "physics_fixture.h"
#include "test_util.h"

using namespace wcf;

namespace {

// A linear density field as rho - rho0 (the engine's density variable, eos.h).
double linear_field(double x, double z) { return 5.0 + 40.0 * x - 25.0 * z; }

// Fluid on a jittered lattice above z = 0 (and only there: the ghost node near the bed sees a
// one-sided neighbourhood), boundary particles below the bed with mirrored ghost nodes.
struct LinearSetup {
  RunConfig cfg;
  ParticleSet ps;
  std::vector<std::uint32_t> boundary;
  LinearSetup(double jitter) {
    test::TankGeometry g;
    g.length = 0.6;
    g.depth = 0.3;
    cfg = test::tank_config(g);
    const double dp = g.dp;
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-jitter * dp, jitter * dp);
    std::uint32_t id = 0;
    for (int j = 0; j < 15; ++j)
      for (int i = 0; i < 30; ++i) {
        const double x = (i + 0.5) * dp + u(rng), z = (j + 0.5) * dp + u(rng);
        ps.push_back(id++, kFluid, x, z, 0.f, 0.f, float(linear_field(x, z)));
      }
    for (int k = 0; k < 4; ++k)
      for (int i = 8; i < 22; i += 3) {
        const double x = (i + 0.5) * dp, z = -(k + 0.5) * dp;
        boundary.push_back(id);
        ps.push_back(id++, kBoundary, x, z, 0.f, 0.f, 0.f, 0.f, float(-2.0 * z));
      }
  }
};

}  // namespace

TEST(Mdbc, CorrectedExtrapolationReproducesLinearFieldExactly) {
  for (double jitter : {0.0, 0.2}) {
    LinearSetup s(jitter);
    const auto ph = test::physics_of(s.cfg, EosMorris::make(1000, 20, 9.81), NoDensityDiffusion{});
    test::PhysicsFixture<decltype(ph)> f(s.cfg, ph, s.ps);
    for (std::uint32_t a : s.boundary) {
      const MdbcSums sums = f.ghost_sums(a);
      ASSERT_GT(sums.n, 10);
      const MdbcResult r = mdbc_extrapolate(sums, -f.ps.gx[a], -f.ps.gz[a], 1e-3f, 0.f);
      ASSERT_EQ(r.mode, 2);
      const double exact = linear_field(f.ps.x[a], f.ps.z[a]);
      // float sums of rho - rho0 (up to 29 kg/m^3 here): exact to 3e-5 kg/m^3 (with rho ~ 1000
      // in the sums, 2e-3)
      EXPECT_NEAR(r.rho_dev, exact, 3e-5) << "boundary particle " << a << " jitter " << jitter;
      // The zeroth-order (Shepard) value misses the gradient: the test can tell them apart.
      const double shepard = sums.b[0] / sums.a[0];
      EXPECT_GT(std::fabs(shepard - exact), 0.05);
    }
  }
}

TEST(Mdbc, FallbacksShepardAndNoNeighbour) {
  LinearSetup s(0.0);
  const auto ph = test::physics_of(s.cfg, EosMorris::make(1000, 20, 9.81), NoDensityDiffusion{});
  test::PhysicsFixture<decltype(ph)> f(s.cfg, ph, s.ps);
  const std::uint32_t a = s.boundary[0];
  const MdbcSums sums = f.ghost_sums(a);
  // determinant limit above any determinant: Shepard value
  const MdbcResult shep = mdbc_extrapolate(sums, -f.ps.gx[a], -f.ps.gz[a], 1e30f, 0.f);
  EXPECT_EQ(shep.mode, 1);
  EXPECT_FLOAT_EQ(shep.rho_dev, sums.b[0] / sums.a[0]);
  // no fluid neighbour: the fallback (the caller's; 0, i.e. rho0, for mDBC)
  const MdbcResult none = mdbc_extrapolate(MdbcSums{}, 0.f, 0.f, 1e-3f, 0.25f);
  EXPECT_EQ(none.mode, 0);
  EXPECT_EQ(none.rho_dev, 0.25f);
  // clamp: boundary density never below rho0 (rho - rho0 never below 0)
  EXPECT_EQ(mdbc_clamp(-10.f), 0.f);
  EXPECT_EQ(mdbc_clamp(4.f), 4.f);
}

// Through the engine's gather (mdbc_boundary_density): hydrostatic fluid gives the
// hydrostatic density extrapolated below the bed (a linear field for Morris).
TEST(Mdbc, BoundaryDensityOfHydrostaticTank) {
  test::TankGeometry g;
  g.length = 0.6;
  g.depth = 0.3;
  RunConfig c = test::tank_config(g);
  const auto ph = test::physics_of(c, EosMorris::make(c.rho0, c.c0, c.gravity), NoDensityDiffusion{});
  test::PhysicsFixture<decltype(ph)> f(c, ph, test::still_water_tank(c, g));
  int checked = 0;
  for (std::uint32_t a = 0; a < f.ps.size(); ++a) {
    if (f.ps.type[a] != kBoundary) continue;
    const double x = f.ps.x[a], z = f.ps.z[a];
    if (!(z < 0 && x > 0.15 && x < 0.45)) continue;  // bed away from the walls
    const float dev = mdbc_boundary_density(a, f.view(), f.cells.view(), ph);
    EXPECT_NEAR(dev, test::hydrostatic_dev(c, z), 1e-5) << "z = " << z;
    ++checked;
  }
  EXPECT_GT(checked, 50);
}

// The entry map (mdbc_entry_weight / _factor) that the CUDA split ghost gather sums by: each
// entry, added term by term in the same order from its weight and factor, equals MdbcSums::add's
// to the bit (the same operations), for random terms; a wrong weight or factor of any entry
// fails (the weights and factors differ in magnitude and sign).
TEST(Mdbc, EntryMapReproducesAdd) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  MdbcSums s;
  float acc[kMdbcEntries] = {};
  for (int b = 0; b < 150; ++b) {
    const float vol = 4e-4f * (1.5f + u(rng)), dev = 3.f * u(rng), dx = 0.05f * u(rng),
                dz = 0.05f * u(rng), w = 20.f * (1.1f + u(rng)), gwx = 300.f * u(rng),
                gwz = 300.f * u(rng);
    s.add(vol, dev, dx, dz, w, gwx, gwz);
    const float weight[3] = {w, gwx, gwz}, factor[3] = {dx, dz, dev};
    for (int k = 0; k < kMdbcEntries; ++k) {
      const float vp = vol * weight[mdbc_entry_weight(k)];
      const int f = mdbc_entry_factor(k);
      acc[k] += (f < 0 ? 1.f : factor[f]) * vp;
    }
  }
  for (int k = 0; k < 9; ++k) EXPECT_EQ(acc[k], s.a[k]) << "entry a[" << k << "]";
  for (int k = 0; k < 3; ++k) EXPECT_EQ(acc[9 + k], s.b[k]) << "entry b[" << k << "]";
}

// The corrector's mDBC pass is optional (RunConfig::mdbc_corrector, on by default; off is a
// measured speed-accuracy trade, docs/engine.md "Step structure"). Off: a step computes the
// boundary densities once, from the state at t^n, and keeps them through the corrector, so after
// one step they are the densities of an mDBC pass over the initial state (evaluate_forces), to
// the round-off of the step's different neighbour order. On: the corrector recomputes them at
// the half step, where the stirred fluid (random velocities up to 0.3 m/s) has moved: they
// differ from the initial pass by orders of magnitude more. Either way the flow is the same to
// well within the step's change.
TEST(Mdbc, CorrectorPassIsOptional) {
  test::TankGeometry g;
  auto config = [&](bool corrector) {
    RunConfig c = test::tank_config(g);
    c.threads = 1;
    c.mdbc_corrector = corrector;
    return c;
  };
  const ParticleSet init = test::stirred_tank(config(false), g, 11, 0.3f);
  InteractionFields at_t0;
  make_cpu_solver(config(false), init)->evaluate_forces(at_t0);  // input order: index = id
  auto boundary_by_id = [&](bool corrector, int steps) {
    auto s = make_cpu_solver(config(corrector), init);
    for (int k = 0; k < steps; ++k) {
      const StepReport r = s->step(1.0);
      EXPECT_FALSE(r.failed) << r.instability.describe();
    }
    std::map<std::uint32_t, std::array<double, 3>> by_id;  // rho - rho0 (boundary), x, z
    const ParticleSet& ps = s->particles();
    for (std::size_t i = 0; i < ps.size(); ++i) by_id[ps.id[i]] = {ps.rho_dev[i], ps.x[i], ps.z[i]};
    return by_id;
  };
  double off_vs_t0 = 0, on_vs_t0 = 0;
  int n_boundary = 0;
  const auto off1 = boundary_by_id(false, 1), on1 = boundary_by_id(true, 1);
  for (std::size_t i = 0; i < init.size(); ++i) {
    if (init.type[i] != kBoundary) continue;
    ++n_boundary;
    off_vs_t0 = std::max(off_vs_t0, std::fabs(off1.at(init.id[i])[0] - at_t0.rho_dev[i]));
    on_vs_t0 = std::max(on_vs_t0, std::fabs(on1.at(init.id[i])[0] - at_t0.rho_dev[i]));
  }
  std::printf("[mdbc corrector] %d boundary particles, one step: max |rho - rho(t0 pass)| off %.3g, "
              "on %.3g kg/m^3\n", n_boundary, off_vs_t0, on_vs_t0);
  ASSERT_GT(n_boundary, 100);
  EXPECT_LT(off_vs_t0, 1e-5);
  EXPECT_GT(on_vs_t0, 1e-3);
  const auto off = boundary_by_id(false, 40), on = boundary_by_id(true, 40);
  double dpos = 0;
  for (const auto& [id, v] : off) {
    const auto& w = on.at(id);
    dpos = std::max({dpos, std::fabs(w[1] - v[1]), std::fabs(w[2] - v[2])});
  }
  std::printf("[mdbc corrector] 40 steps, off against on: max |dx| %.3g m (%.3g dp)\n", dpos, dpos / g.dp);
  EXPECT_LT(dpos, 0.01 * g.dp);
}
