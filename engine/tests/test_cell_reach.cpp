// Finer neighbour-search cells (RunConfig::cell_reach, wcf-engine --cell-reach): cells of side
// 2h / R with a (2R + 1)^2 stencil find exactly the pairs of the 3 x 3 stencil of 2h cells, so
// the physics is the same and only the order of the sums changes (docs/engine.md "Neighbour
// search"). Checked on the CPU backend for R = 2, 3, 4 against R = 1 on a still tank stirred
// with random velocities of up to 0.3 m/s (0.14 sqrt(g d)): one force evaluation (the same pair
// count, forces within 2e-4 of the largest: float sums of large pressure terms that cancel,
// reordered; measured 2.6e-5) and 100 steps (time within 1e-6, measured 1e-8; positions within
// 1e-6 dp, measured 5e-9 m = 2.5e-7 dp; velocities within 1e-5 m/s, measured 3e-7). A missing
// pair would show at once in the pair count and at 1e-2 of the forces.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "backend/cpu/solver_cpu.h"
#include "test_util.h"

using namespace wcf;

namespace {

RunConfig config_with_reach(int reach) {
  test::TankGeometry g;
  RunConfig c = test::tank_config(g);
  c.cell_reach = reach;
  c.threads = 1;
  return c;
}

double max_abs(const std::vector<float>& v) {
  double m = 0;
  for (float x : v) m = std::max(m, double(std::fabs(x)));
  return m;
}

}  // namespace

TEST(CellReach, FinerCellsFindTheSamePairsAndForces) {
  test::TankGeometry g;
  InteractionFields ref;
  {
    const RunConfig c = config_with_reach(1);
    auto s = make_cpu_solver(c, test::stirred_tank(c, g, 2024, 0.3f));
    s->evaluate_forces(ref);
  }
  // the reference order: by id (the solvers reorder by cell, and the cells differ)
  ASSERT_GT(ref.pairs, 100000u);
  for (int reach : {2, 3, 4}) {
    const RunConfig c = config_with_reach(reach);
    auto s = make_cpu_solver(c, test::stirred_tank(c, g, 2024, 0.3f));
    InteractionFields f;
    s->evaluate_forces(f);
    EXPECT_EQ(f.pairs, ref.pairs) << "reach " << reach;
    // evaluate_forces does not reorder: particles() is the input order for both
    const double ta = 2e-4 * max_abs(ref.az), td = 2e-4 * max_abs(ref.drho);
    double dax = 0, daz = 0, dd = 0;
    for (std::size_t i = 0; i < ref.ax.size(); ++i) {
      dax = std::max(dax, double(std::fabs(f.ax[i] - ref.ax[i])));
      daz = std::max(daz, double(std::fabs(f.az[i] - ref.az[i])));
      dd = std::max(dd, double(std::fabs(f.drho[i] - ref.drho[i])));
    }
    EXPECT_LE(dax, ta) << "reach " << reach;
    EXPECT_LE(daz, ta) << "reach " << reach;
    EXPECT_LE(dd, td) << "reach " << reach;
  }
}

TEST(CellReach, HundredStepsAgreeToRoundOff) {
  test::TankGeometry g;
  auto run = [&](int reach) {
    const RunConfig c = config_with_reach(reach);
    auto s = make_cpu_solver(c, test::stirred_tank(c, g, 2024, 0.3f));
    for (int k = 0; k < 100; ++k) {
      const StepReport r = s->step(1.0);
      EXPECT_FALSE(r.failed) << r.instability.describe();
    }
    std::map<std::uint32_t, std::array<double, 4>> by_id;
    const ParticleSet& ps = s->particles();
    for (std::size_t i = 0; i < ps.size(); ++i)
      by_id[ps.id[i]] = {ps.x[i], ps.z[i], ps.vx[i], ps.vz[i]};
    return std::make_pair(s->time(), by_id);
  };
  const auto ref = run(1);
  for (int reach : {2, 4}) {
    const auto got = run(reach);
    EXPECT_NEAR(got.first, ref.first, 1e-6 * ref.first) << "reach " << reach;
    ASSERT_EQ(got.second.size(), ref.second.size());
    double dpos = 0, dvel = 0;
    for (const auto& [id, v] : ref.second) {
      const auto& w = got.second.at(id);
      dpos = std::max({dpos, std::fabs(w[0] - v[0]), std::fabs(w[1] - v[1])});
      dvel = std::max({dvel, std::fabs(w[2] - v[2]), std::fabs(w[3] - v[3])});
    }
    std::printf("[cell reach %d] after 100 steps: max |dx| %.3g m, max |dv| %.3g m/s\n", reach, dpos,
                dvel);
    EXPECT_LT(dpos, 1e-6 * g.dp) << "reach " << reach;
    EXPECT_LT(dvel, 1e-5) << "reach " << reach;
  }
}
