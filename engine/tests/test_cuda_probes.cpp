// The pieces of probe_surface that the CUDA probe kernel computes in parallel (host, no GPU
// needed), and in-run probes on the CUDA backend through the driver (app/simulation.cpp run_case, look-ahead
// batches): out/probes.csv of `--backend cuda` against `--backend cpu` on a small still-water
// tank, and a GPU run interrupted and restarted against an uninterrupted one. The probe physics
// itself (physics/probe.h) is tested in test_probe.cpp, the device kernel against the host's
// evaluation in test_cuda_obc.cpp (CudaProbes.*). Skipped without a CUDA device.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "app/simulation.h"
#include "backend/cuda/solver_cuda.h"
#include "core/run_config.h"
#include "io/snapshot.h"
#include "neighbour/cell_list.h"
#include "physics/probe.h"
#include "probe_fixture.h"
#include "test_util.h"

using namespace wcf;
namespace fs = std::filesystem;
using namespace wcf::probe_fixture;

namespace {

RunOptions opts(const std::string& backend, long long max_steps = -1, bool restart = false) {
  RunOptions o;
  o.backend = backend;
  o.threads = 1;
  o.max_steps = max_steps;
  o.restart = restart;
  o.progress_s = 0;
  o.fsync = false;
  return o;
}

// probe_surface as the CUDA kernel computes it (solver_cuda.cu probe_kernel), with `threads`
// threads: extents of the rows tid, tid + threads, ... merged; the mass sums of the scan heights
// one by one; the down-crossing over the stored values, found by their index.
double surface_in_pieces(const ProbeCloud& c, const WendlandKernel2D& k, double x, double dp,
                         double rho0, const ProbeMethod& pm, int threads) {
  const double two_h = 2.0 * static_cast<double>(k.h);
  double lo = 0, hi = 0;
  bool any = false;
  for (int tid = 0; tid < threads; ++tid)
    for (int row = tid; row < c.grid.ncz; row += threads) {
      double a = 0, b = 0;
      if (probe_column_extent_rows(c, x, two_h, row, row + 1, a, b)) {
        if (!any || a < lo) lo = a;
        if (!any || b > hi) hi = b;
        any = true;
      }
    }
  if (!any) return NAN;
  const double dz = pm.dz_over_dp * dp;
  const int nz = probe_scan_count(lo, hi, two_h, dz);
  std::vector<double> sig(static_cast<std::size_t>(nz));
  for (int i = nz - 1; i >= 0; --i) sig[i] = probe_mass_sum(c, k, x, lo + dz * i);  // any order
  return probe_first_downcrossing(lo, dz, nz, pm.fraction * rho0, [&](double zk) {
    const long long i = std::llround((zk - lo) / dz);
    return sig[i < 0 ? 0 : (i >= nz ? nz - 1 : i)];
  });
}

}  // namespace

// The kernel's decomposition of probe_surface gives its result bit for bit (host arithmetic),
// for 1, 7 and 128 threads, on a still-water tank whose surface is raised into a bump
// (z scaled by 1 + 0.3 exp(-((x - 0.5) / 0.2)^2)) and jittered, at 46 gauges across it and
// beyond (x > 1.09 m: no fluid within 2h, NaN); probe_column_extent_rows over all rows equals
// probe_column_extent.
TEST(ProbeBlocks, PiecesEqualProbeSurface) {
  test::TankGeometry g;
  g.length = 1.0;
  g.depth = 0.3;
  RunConfig c = test::tank_config(g);
  ParticleSet ps = test::still_water_tank(c, g);
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.type[i] != kFluid) continue;
    const double bump = 1.0 + 0.3 * std::exp(-std::pow((ps.x[i] - 0.5) / 0.2, 2));
    ps.z[i] = ps.z[i] * bump + 0.1 * c.dp * std::sin(37.0 * i);
    ps.x[i] += 0.1 * c.dp * std::cos(53.0 * i);
  }
  CellList cells;
  cells.configure_support(c.domain_xmin, c.domain_xmax + 0.5, c.domain_zmin, c.domain_zmax,
                          2.0 * c.h, 1);
  cells.build(ps.x.data(), ps.z.data(), ps.size());
  const ProbeCloud pc = probe_cloud(ps, c.mass_fluid, c.rho0, cells.view());
  const WendlandKernel2D k = WendlandKernel2D::make(c.h);
  const ProbeMethod pm;
  int wet = 0, dry = 0;
  for (int j = 0; j <= 45; ++j) {
    const double x = -0.05 + 0.03 * j;
    const double ref = probe_surface(pc, k, x, c.dp, c.rho0, pm);
    if (std::isnan(ref)) ++dry; else ++wet;
    for (int threads : {1, 7, 128}) {
      const double got = surface_in_pieces(pc, k, x, c.dp, c.rho0, pm, threads);
      if (std::isnan(ref)) EXPECT_TRUE(std::isnan(got)) << "x = " << x;
      else EXPECT_EQ(got, ref) << "x = " << x << ", " << threads << " threads";
    }
    double a0 = 0, b0 = 0, a1 = 0, b1 = 0;
    const bool e0 = probe_column_extent(pc, x, 2.0 * c.h, a0, b0);
    const bool e1 = probe_column_extent_rows(pc, x, 2.0 * c.h, 0, pc.grid.ncz, a1, b1);
    EXPECT_EQ(e0, e1) << "x = " << x;
    if (e0) {
      EXPECT_EQ(a0, a1);
      EXPECT_EQ(b0, b1);
    }
  }
  EXPECT_GT(wet, 30);  // the premises: most gauges wet, some beyond the water dry
  EXPECT_GT(dry, 3);
}

// 0.06 s, probes every 0.005 s: the GPU run is accepted (no refusal), writes the same header
// and 13 rows as the CPU run, each time within 1e-7 s of the CPU's (the sum of the steps; the
// step counts of the rows match when the times do), eta within 1e-5 m (5e-4 dp) and u, w within
// 1e-4 m/s (the CLI parity's velocity bound, docs/performance.md) of the CPU's.
TEST(CudaProbes, DriverWritesTheCpuRows) {
  if (!cuda::device_available()) GTEST_SKIP() << "no CUDA device";
  const fs::path a = probe_tank("cuda_cpu", 0.06, 0.005);
  const fs::path b = probe_tank("cuda_gpu", 0.06, 0.005);
  std::ostringstream err;
  ASSERT_EQ(run_case(a.string(), opts("cpu"), err), kExitOk) << err.str();
  ASSERT_EQ(run_case(b.string(), opts("cuda"), err), kExitOk) << err.str();
  const auto rc = lines(slurp(a / "out" / "probes.csv"));
  const auto rg = lines(slurp(b / "out" / "probes.csv"));
  ASSERT_EQ(rc.size(), 1u + 13u);
  ASSERT_EQ(rg.size(), rc.size()) << slurp(b / "out" / "probes.csv");
  EXPECT_EQ(rg[0], rc[0]);
  double d_t = 0, d_eta = 0, d_v = 0;
  for (std::size_t k = 1; k < rc.size(); ++k) {
    double c[4], g[4];
    ASSERT_EQ(std::sscanf(rc[k].c_str(), "%lf,%lf,%lf,%lf", &c[0], &c[1], &c[2], &c[3]), 4) << rc[k];
    ASSERT_EQ(std::sscanf(rg[k].c_str(), "%lf,%lf,%lf,%lf", &g[0], &g[1], &g[2], &g[3]), 4) << rg[k];
    for (int i = 0; i < 4; ++i) ASSERT_TRUE(std::isfinite(c[i]) && std::isfinite(g[i])) << rg[k];
    d_t = std::max(d_t, std::fabs(g[0] - c[0]));
    d_eta = std::max(d_eta, std::fabs(g[1] - c[1]));
    d_v = std::max({d_v, std::fabs(g[2] - c[2]), std::fabs(g[3] - c[3])});
  }
  std::printf("[cuda probes] driver: %zu rows, max |gpu-cpu| t %.3g s, eta %.3g m, u/w %.3g m/s\n",
              rc.size() - 1, d_t, d_eta, d_v);
  EXPECT_LT(d_t, 1e-7);
  EXPECT_LT(d_eta, 1e-5);
  EXPECT_LT(d_v, 1e-4);
}

// A GPU run stopped at step 50 (between probe times) and restarted gives the same probes.csv,
// byte for byte, as an uninterrupted GPU run (restart is bit-identical on the same GPU; the
// device's next probe index is recomputed from the checkpoint's time as the driver does).
TEST(CudaProbes, RestartKeepsTheSeries) {
  if (!cuda::device_available()) GTEST_SKIP() << "no CUDA device";
  const fs::path a = probe_tank("cuda_restart_a", 0.06, 0.005);
  const fs::path b = probe_tank("cuda_restart_b", 0.06, 0.005);
  std::ostringstream err;
  ASSERT_EQ(run_case(a.string(), opts("cuda"), err), kExitOk) << err.str();
  ASSERT_EQ(run_case(b.string(), opts("cuda", 50), err), kExitOk) << err.str();
  const std::size_t rows50 = lines(slurp(b / "out" / "probes.csv")).size();
  ASSERT_EQ(run_case(b.string(), opts("cuda", -1, true), err), kExitOk) << err.str();
  const std::string sa = slurp(a / "out" / "probes.csv");
  EXPECT_EQ(lines(sa).size(), 1u + 13u);
  EXPECT_LT(rows50, lines(sa).size());  // the interruption was inside the series
  EXPECT_EQ(slurp(b / "out" / "probes.csv"), sa);
}
