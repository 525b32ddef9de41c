// In-run probes: the physics of physics/probe.h against closed forms, the probe list reader
// (io/probes.h) and the driver (out/probes.csv rows, restart consistency).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <sstream>

#include "app/simulation.h"
#include "core/run_config.h"
#include "io/probes.h"
#include "io/snapshot.h"
#include "neighbour/cell_list.h"
#include "physics/probe.h"
#include "probe_fixture.h"
#include "test_util.h"

using namespace wcf;
namespace fs = std::filesystem;

namespace {

// Fluid at (i + 1/2, j + 1/2) dp (+ jitter) over [0, L] x [0, d], rho0, plus optional boundary
// particles below the bed carrying a garbage velocity (probes must ignore them).
struct Cloud {
  ParticleSet ps;
  CellList cells;
  double dp = 0.02, h = 0, L = 1.0, d = 0.4, rho0 = 1000.0, mass = 0;
  ProbeCloud view() {
    cells.build(ps.x.data(), ps.z.data(), ps.size());
    return probe_cloud(ps, mass, rho0, cells.view());
  }
};

template <class Vel>
Cloud lattice(double jitter, bool with_bed, Vel vel) {
  Cloud c;
  c.h = 1.5 * std::sqrt(2.0) * c.dp;
  c.mass = c.rho0 * c.dp * c.dp;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-jitter, jitter);
  std::uniform_real_distribution<float> r(-10.f, 10.f);  // rho - rho0: rho in [990, 1010]
  std::uint32_t id = 0;
  const int nx = static_cast<int>(std::lround(c.L / c.dp)), nz = static_cast<int>(std::lround(c.d / c.dp));
  for (int j = 0; j < nz; ++j)
    for (int i = 0; i < nx; ++i) {
      const double x = (i + 0.5 + u(rng)) * c.dp, z = (j + 0.5 + u(rng)) * c.dp;
      float vx, vz;
      vel(x, z, vx, vz);
      c.ps.push_back(id++, kFluid, x, z, vx, vz, jitter > 0 ? r(rng) : 0.f);
    }
  if (with_bed)
    for (int k = 0; k < 5; ++k)
      for (int i = 0; i < nx; ++i)
        c.ps.push_back(id++, kBoundary, (i + 0.5) * c.dp, -(k + 0.5) * c.dp, 99.f, -99.f, 0.f);
  c.cells.configure_support(-0.2, c.L + 0.2, -0.2, c.d + 0.5, 2.0 * c.h, 1);
  return c;
}

void still(double, double, float& vx, float& vz) { vx = vz = 0.f; }

}  // namespace

// The mass sum of a perfect lattice equals rho0 in the interior (the kernel's partition of
// unity on the lattice, Eq. 2 with A = 1): within 0.5 %.
TEST(ProbePhysics, MassSumIsRho0InsideALattice) {
  Cloud c = lattice(0.0, true, still);
  const ProbeCloud v = c.view();
  const auto k = WendlandKernel2D::make(c.h);
  for (double z : {0.1, 0.2, 0.25})
    EXPECT_NEAR(probe_mass_sum(v, k, 0.5, z), c.rho0, 5e-3 * c.rho0) << "z = " << z;
  // far above the water: no fluid within 2h
  EXPECT_EQ(probe_mass_sum(v, k, 0.5, c.d + 3 * c.h), 0.0);
}

// Still water of depth d: the surface probe reads d. With the lattice fraction 0.5 the
// crossing is exact to 0.01 dp; the calibrated 0.52 (the default, docs/postproc.md) reads the
// perfect lattice 0.055 dp low (postproc's documented figure): within [-0.08, -0.03] dp.
TEST(ProbePhysics, StillWaterSurfaceIsTheDepth) {
  Cloud c = lattice(0.0, true, still);
  const ProbeCloud v = c.view();
  const auto k = WendlandKernel2D::make(c.h);
  ProbeMethod half;
  half.fraction = 0.5;
  for (double x : {0.3, 0.51, 0.7}) {
    const double zs = probe_surface(v, k, x, c.dp, c.rho0, half);
    EXPECT_NEAR(zs, c.d, 0.01 * c.dp) << "x = " << x;
    const double zc = probe_surface(v, k, x, c.dp, c.rho0, ProbeMethod{});
    EXPECT_LT(zc - c.d, -0.03 * c.dp) << "x = " << x;
    EXPECT_GT(zc - c.d, -0.08 * c.dp) << "x = " << x;
  }
  // a dry column (beyond the water, farther than 2h): NaN
  EXPECT_TRUE(std::isnan(probe_surface(v, k, c.L + 2.5 * c.h, c.dp, c.rho0, half)));
}

// The crossing search on a closed form: sigma(z) = 1000 (1 - z) crosses 520 at z = 0.48
// exactly (linear interpolation is exact for a linear sigma), after starting dry below 0.1.
TEST(ProbePhysics, FirstDowncrossingIsLinearlyInterpolated) {
  auto sigma = [](double z) { return z < 0.1 ? 0.0 : 1000.0 * (1.0 - z); };
  EXPECT_NEAR(probe_first_downcrossing(0.0, 0.03, 40, 520.0, sigma), 0.48, 1e-12);
  // never wet, or never dry again: NaN
  EXPECT_TRUE(std::isnan(probe_first_downcrossing(0.0, 0.03, 40, 2000.0, sigma)));
  EXPECT_TRUE(std::isnan(probe_first_downcrossing(0.0, 0.01, 30, 520.0, sigma)));
}

// A uniform field is reproduced exactly (to float round-off) by the corrected interpolation,
// also with one-sided support (next to the surface and the bed) and on a jittered cloud of
// varying density; the boundary particles' garbage velocity is ignored.
TEST(ProbePhysics, UniformVelocityIsExact) {
  Cloud c = lattice(0.25, true, [](double, double, float& vx, float& vz) {
    vx = 0.3f;
    vz = -0.125f;
  });
  const ProbeCloud v = c.view();
  const auto k = WendlandKernel2D::make(c.h);
  for (double z : {0.005, 0.1, 0.2, 0.39}) {
    const ProbeVelocity pv = probe_velocity(v, k, 0.5, z, 1e-3);
    EXPECT_EQ(pv.mode, 2) << "z = " << z;
    EXPECT_NEAR(pv.u, 0.3, 1e-6) << "z = " << z;
    EXPECT_NEAR(pv.w, -0.125, 1e-6) << "z = " << z;
  }
  const ProbeVelocity none = probe_velocity(v, k, 0.5, c.d + 3 * c.h, 1e-3);
  EXPECT_EQ(none.mode, 0);
  EXPECT_TRUE(std::isnan(none.u) && std::isnan(none.w));
}

// A linear field u = 0.2 + 0.5 x - 1.5 z, w = -0.1 + 0.25 x + 0.75 z is reproduced exactly by
// the first-order fit wherever the neighbours span 2-D, next to the bed and the surface too
// (where Shepard, the zeroth-order average, is off by O(h |grad u|)).
TEST(ProbePhysics, LinearVelocityIsExactWhereShepardIsNot) {
  auto U = [](double x, double z) { return 0.2 + 0.5 * x - 1.5 * z; };
  auto W = [](double x, double z) { return -0.1 + 0.25 * x + 0.75 * z; };
  Cloud c = lattice(0.25, true, [&](double x, double z, float& vx, float& vz) {
    vx = static_cast<float>(U(x, z));
    vz = static_cast<float>(W(x, z));
  });
  const ProbeCloud v = c.view();
  const auto k = WendlandKernel2D::make(c.h);
  for (double z : {0.01, 0.15, 0.38}) {
    const ProbeVelocity pv = probe_velocity(v, k, 0.45, z, 1e-3);
    ASSERT_EQ(pv.mode, 2);
    EXPECT_NEAR(pv.u, U(0.45, z), 2e-6) << "z = " << z;
    EXPECT_NEAR(pv.w, W(0.45, z), 2e-6) << "z = " << z;
  }
  // Shepard (det_min above any determinant) is biased next to the bed by about h |du/dz|/2
  const ProbeVelocity sh = probe_velocity(v, k, 0.45, 0.01, 1e9);
  EXPECT_EQ(sh.mode, 1);
  EXPECT_GT(std::fabs(sh.u - U(0.45, 0.01)), 0.005);
}

TEST(ProbeList, ParsesAndRejectsWithFileAndLine) {
  const auto p = parse_probes("name,kind,x,z\nG1,eta,5.5,\nV1,velocity,2,0.3\n", "probes.csv");
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[0].kind, ProbeSpec::Kind::eta);
  EXPECT_EQ(p[1].kind, ProbeSpec::Kind::velocity);
  EXPECT_EQ(p[1].z, 0.3);
  EXPECT_EQ(probe_csv_header(p), "time,G1_eta,V1_u,V1_w\n");
  auto err = [](const std::string& text) -> std::string {
    try {
      parse_probes(text, "probes.csv");
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(err("name,x\n").find("probes.csv:1: expected the header"), std::string::npos);
  EXPECT_NE(err("name,kind,x,z\nG,wave,1,\n").find("probes.csv:2: probe 'G': kind"), std::string::npos);
  EXPECT_NE(err("name,kind,x,z\nG,eta,1,\nG,eta,2,\n").find("probes.csv:3: probe name 'G' used twice"),
            std::string::npos);
  EXPECT_NE(err("name,kind,x,z\nV,velocity,1,\n").find("probes.csv:2: probe 'V': z"), std::string::npos);
  EXPECT_NE(err("name,kind,x,z\nG,eta,0x1p3,\n").find("probes.csv:2: probe 'G': x"), std::string::npos);
  EXPECT_NE(err("name,kind,x,z\n").find("no probes"), std::string::npos);
  EXPECT_NE(err("name,kind,x,z\nG,eta,1\n").find("expected 4"), std::string::npos);
}

TEST(RunConfigProbes, KeysAreReadAndChecked) {
  RunConfig c = test::tank_config(test::TankGeometry{});
  c.probes_file = "probes.csv";
  c.probe_dt = 0.01;
  const RunConfig r = parse_run_config(format_run_config(c), "run.conf");
  EXPECT_EQ(r.probes_file, "probes.csv");
  EXPECT_EQ(r.probe_dt, 0.01);
  auto err = [](RunConfig x) -> std::string {
    try {
      parse_run_config(format_run_config(x), "run.conf");
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  RunConfig bad = c;
  bad.probe_dt = 0;
  EXPECT_NE(err(bad).find("key 'probe_dt': expected a sampling interval > 0"), std::string::npos);
  bad = c;
  bad.probes_file = "";
  EXPECT_NE(err(bad).find("key 'probe_dt': expected 0 when probes_file = none"), std::string::npos);
  bad = c;
  bad.probe_dt = 1.0;  // > t_end 0.3
  EXPECT_NE(err(bad).find("probe_dt <= t_end"), std::string::npos);
  bad.probes_file = "";
  bad.probe_dt = 0;
  EXPECT_EQ(err(bad), "");
}

using namespace wcf::probe_fixture;

namespace {

RunOptions quiet(long long max_steps = -1, bool restart = false) {
  RunOptions o;
  o.threads = 1;
  o.max_steps = max_steps;
  o.restart = restart;
  o.progress_s = 0;
  return o;
}

}  // namespace

// probes.csv has the header, one row at t = 0 and one per probe time k * probe_dt (the step
// reaching it: time in [k probe_dt, k probe_dt + dt)); still water reads eta ~ 0 and v ~ 0.
TEST(RunCaseProbes, StillWaterTankWritesOneRowPerProbeTime) {
  const fs::path dir = probe_tank("rows", 0.06, 0.005);
  std::ostringstream err;
  ASSERT_EQ(run_case(dir.string(), quiet(), err), kExitOk) << err.str();
  const auto rows = lines(slurp(dir / "out" / "probes.csv"));
  ASSERT_EQ(rows.size(), 1u + 13u) << slurp(dir / "out" / "probes.csv");
  EXPECT_EQ(rows[0], "time,mid_eta,v_u,v_w");
  const double dt_max = 0.2 * 1.5 * std::sqrt(2.0) * 0.02 / (10 * std::sqrt(9.81 * 0.2));  // cfl h / c0
  for (std::size_t k = 1; k < rows.size(); ++k) {
    double t, eta, u, w;
    ASSERT_EQ(std::sscanf(rows[k].c_str(), "%lf,%lf,%lf,%lf", &t, &eta, &u, &w), 4) << rows[k];
    const double due = (k - 1) * 0.005;
    EXPECT_GE(t, due - 1e-12) << rows[k];
    EXPECT_LT(t, due + dt_max) << rows[k];
    EXPECT_LT(std::fabs(eta), 0.1 * 0.02) << rows[k];  // within 0.1 dp of the still level
    EXPECT_LT(std::fabs(u), 0.02) << rows[k];
    EXPECT_LT(std::fabs(w), 0.02) << rows[k];
  }
}

// A run stopped between outputs and restarted gives the same probes.csv as an uninterrupted
// one (CPU, one thread: bit-identical): rows after the checkpoint are dropped and resampled.
TEST(RunCaseProbes, RestartKeepsProbesConsistent) {
  const fs::path a = probe_tank("restart_a", 0.1, 0.005);
  const fs::path b = probe_tank("restart_b", 0.1, 0.005);
  std::ostringstream err;
  ASSERT_EQ(run_case(a.string(), quiet(), err), kExitOk) << err.str();
  ASSERT_EQ(run_case(b.string(), quiet(50), err), kExitOk) << err.str();
  const std::string ck50 = slurp(b / "out" / "checkpoint.bin");
  const std::size_t rows50 = lines(slurp(b / "out" / "probes.csv")).size();
  // continue to step 120, then go back to the step-50 checkpoint (as after a kill that left
  // probe rows newer than its checkpoint) and run to the end
  ASSERT_EQ(run_case(b.string(), quiet(120, true), err), kExitOk) << err.str();
  EXPECT_GT(lines(slurp(b / "out" / "probes.csv")).size(), rows50 + 3);
  spit(b / "out" / "checkpoint.bin", ck50);
  ASSERT_EQ(run_case(b.string(), quiet(-1, true), err), kExitOk) << err.str();
  EXPECT_EQ(lines(slurp(a / "out" / "probes.csv")).size(), 1u + 21u);
  EXPECT_EQ(slurp(b / "out" / "probes.csv"), slurp(a / "out" / "probes.csv"));
  // a probe list changed since the checkpoint: the case hash refuses the restart
  spit(b / "probes.csv", "name,kind,x,z\nother,eta,0.1,\n");
  EXPECT_EQ(run_case(b.string(), quiet(-1, true), err), kExitBadInput);
}

// A bad probe list is bad input naming the file and line; nothing is run.
TEST(RunCaseProbes, BadProbeListIsRefused) {
  const fs::path dir = probe_tank("bad", 0.02, 0.005);
  spit(dir / "probes.csv", "name,kind,x,z\nmid,surface,0.2,\n");
  std::ostringstream err;
  EXPECT_EQ(run_case(dir.string(), quiet(), err), kExitBadInput);
  EXPECT_NE(err.str().find("probes.csv:2: probe 'mid': kind"), std::string::npos) << err.str();
}
