// CUDA backend with open boundaries: a short flume with a regular wave on a following current,
// Flather absorption at both buffers and a damping zone (vertical component), run on the CPU
// and the GPU from the same particles. Checks particle counts, created/removed, the exact mass
// balance on each backend, the fields matched by id, the absorbing corrections; that the
// look-ahead batches give the one-step result bit for bit; and, over a longer run, that a
// surface gauge (kernel mass sum, postproc's method) agrees. Skipped without a CUDA device.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <vector>

#include "backend/cpu/solver_cpu.h"
#include "backend/cuda/solver_cuda.h"
#include "physics/kernel_wendland.h"
#include "test_util.h"

using namespace wcf;

namespace {

#define SKIP_WITHOUT_DEVICE() \
  if (!cuda::device_available()) GTEST_SKIP() << "no CUDA device"

struct Flume {
  RunConfig cfg;
  ParticleSet ps;
  OpenBoundaryInputs obc;
};

// Fluid [0, 2] x [0, 0.3] m at dp = 0.025 with vx = U; the buffers (8 layers) are built by the
// solver; bed of 5 layers. Inlet: linear wave H = 2 cm, T = 1 s (ramped over the first period)
// on U = 0.1 m/s, one section, three heights; outlet: U uniform. Flather at both ends, damping
// of vz over [1.4, 2] m (beta 20 1/s).
Flume make_wave_current_flume() {
  Flume f;
  test::TankGeometry g;
  g.length = 2.0;
  g.depth = 0.3;
  g.dp = 0.025;
  RunConfig& c = f.cfg;
  c = test::tank_config(g);
  const double dp = g.dp, d = g.depth, U = 0.1, a = 0.01, T = 1.0;
  const int nb = 8, nl = 5;
  const double w = nb * dp;
  c.domain_xmin = -w - 0.2;
  c.domain_xmax = g.length + w + 0.2;
  c.domain_zmin = -0.2;
  c.domain_zmax = d + 0.4;
  c.t_end = 100;
  c.dt_out = 100;
  c.open_boundaries = true;
  c.inlet_x = 0.0;
  c.outlet_x = g.length;
  c.buffer_layers = nb;
  c.inlet_file = "inlet.dat";
  c.current_file = "current.dat";
  c.outlet_level = d;
  c.obc_det_min = 1e-3;
  c.inlet_absorption = true;
  c.outlet_absorption = true;
  c.absorption_strip = 0.3;  // Ws / 2 = 6 dp
  c.absorption_tau = 0.1 * g.length / std::sqrt(c.gravity * d);
  c.damping = true;
  c.damping_x0 = 1.4;
  c.damping_x1 = 2.0;
  c.damping_beta = 20.0;
  c.damping_x = false;
  c.damping_z = true;
  const int nx = static_cast<int>(std::lround(g.length / dp));
  const int nz = static_cast<int>(std::lround(d / dp));
  std::uint32_t id = 0;
  for (int j = 0; j < nz; ++j)
    for (int i = 0; i < nx; ++i) {
      const double z = (j + 0.5) * dp;
      f.ps.push_back(id++, kFluid, (i + 0.5) * dp, z, float(U), 0.f, test::hydrostatic_rho(c, z));
    }
  for (int k = 0; k < nl; ++k)
    for (int i = -nb; i < nx + nb; ++i) {
      const double z = -(k + 0.5) * dp;
      f.ps.push_back(id++, kBoundary, (i + 0.5) * dp, z, 0.f, 0.f, test::hydrostatic_rho(c, z),
                     0.f, float(-2.0 * z));
    }
  // linear dispersion omega^2 = g k tanh(k d)
  const double om = 2.0 * M_PI / T;
  double k = om * om / c.gravity;
  for (int it = 0; it < 50; ++it) k = om * om / (c.gravity * std::tanh(k * d));
  InletSeries& s = f.obc.inlet;
  s.still_water_level = d;
  s.n_sections = 1;
  s.n_heights = 3;
  s.x_sections = {-0.5 * w};
  s.heights = {0.25 * d, 0.5 * d, 0.75 * d};
  const int rows = 1001;
  s.n_rows = rows;
  s.t_end = 10.0;
  for (int r = 0; r < rows; ++r) {
    const double t = 0.01 * r;
    const double ramp = std::min(1.0, t / T);
    const double ph = std::sin(om * t);
    s.t.push_back(t);
    s.zs.push_back(float(d + ramp * a * ph));
    for (double zh : s.heights)
      s.u.push_back(float(U + ramp * a * om * std::cosh(k * zh) / std::sinh(k * d) * ph));
  }
  f.obc.has_inlet = true;
  f.obc.current.z = {0.f, float(d)};
  f.obc.current.u = {float(U), float(U)};
  f.obc.has_current = true;
  return f;
}

struct Diff {
  double pos = 0, vel = 0, rho = 0;
  std::size_t common = 0, type_changed = 0;
};

// Largest differences over the particles present in both (same id and type).
Diff compare(const ParticleSet& a, const ParticleSet& b) {
  std::map<std::uint32_t, std::size_t> at;
  for (std::size_t i = 0; i < b.size(); ++i) at[b.id[i]] = i;
  Diff d;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const auto it = at.find(a.id[i]);
    if (it == at.end()) continue;
    const std::size_t j = it->second;
    if (a.type[i] != b.type[j]) {
      ++d.type_changed;
      continue;
    }
    ++d.common;
    d.pos = std::max({d.pos, std::fabs(a.x[i] - b.x[j]), std::fabs(a.z[i] - b.z[j])});
    d.vel = std::max({d.vel, double(std::fabs(a.vx[i] - b.vx[j])), double(std::fabs(a.vz[i] - b.vz[j]))});
    if (a.type[i] != kBoundary) d.rho = std::max(d.rho, std::fabs(double(a.rho[i]) - b.rho[j]));
  }
  return d;
}

long long count_diff(std::size_t a, std::size_t b) { return std::llabs((long long)a - (long long)b); }

// Fluid mass balance of one backend, in particles: n_fluid(t) - n_fluid(0) = in - out exactly
// (every counter is a whole number of particles of mass m).
void expect_mass_balance(const Solver& s, const ParticleSet& ps, std::size_t n_fluid0, double m,
                         const char* who) {
  const OpenBoundaryCounters oc = s.open_boundary_counters();
  const double in = oc.mass_in[0] + oc.mass_in[1], out = oc.mass_out[0] + oc.mass_out[1];
  const long long nin = std::llround(in / m), nout = std::llround(out / m);
  EXPECT_NEAR(in, nin * m, 1e-9 * std::max(1.0, in)) << who;
  const long long nf = static_cast<long long>(ps.count_by_type()[kFluid]);
  EXPECT_EQ(nf - static_cast<long long>(n_fluid0), nin - nout) << who;
}

// Surface elevation at x from the fluid particles: the kernel mass sum sigma(z) up a vertical
// line (dz = dp / 8), the surface where it first falls below rho0 / 2 (postproc gauges'
// method, docs/postproc.md).
double surface_eta(const ParticleSet& ps, const RunConfig& c, double x) {
  const WendlandKernel2D W = WendlandKernel2D::make(c.h);
  std::vector<std::size_t> near;
  double zmin = 1e30, zmax = -1e30;
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.type[i] == kFluid && std::fabs(ps.x[i] - x) < 2 * c.h) {
      near.push_back(i);
      zmin = std::min(zmin, ps.z[i]);
      zmax = std::max(zmax, ps.z[i]);
    }
  if (near.empty()) return NAN;
  const double dz = c.dp / 8, thr = 0.5 * c.rho0;
  double prev_z = zmin, prev_s = -1;
  bool wet = false;
  for (double z = zmin; z <= zmax + 2 * c.h; z += dz) {
    double sig = 0;
    for (std::size_t i : near) {
      const double r = std::hypot(ps.x[i] - x, ps.z[i] - z);
      if (r < 2 * c.h) sig += c.mass_fluid * W.w(static_cast<float>(r));
    }
    if (sig >= thr) wet = true;
    if (wet && sig < thr) {
      const double f = (prev_s - thr) / (prev_s - sig);
      return prev_z + f * dz - c.still_water_level;
    }
    prev_z = z;
    prev_s = sig;
  }
  return NAN;
}

}  // namespace

// 300 steps (~0.2 s, a third of a layer through each interface plus the wave's motion) on both
// backends, one step per call. Tolerances: counts by type, created and removed within 1
// particle (a crossing decided a step apart because positions differ by float rounding; none
// was seen), fields of the common particles: positions 2e-5 m (8e-4 dp), velocities 2e-3 m/s,
// fluid densities 0.05 kg/m^3; Flather corrections 1e-4 m/s. The GPU contracts FMAs and sums
// neighbours in another grouping (see CudaLoop.ParityWithCpu: 1e-6 m after 50 steps of a tank).
TEST(CudaObc, WaveCurrentFlumeMatchesCpu) {
  SKIP_WITHOUT_DEVICE();
  Flume f = make_wave_current_flume();
  auto cpu = make_cpu_solver(f.cfg, f.ps, f.obc);
  auto gpu = cuda::make_cuda_solver(f.cfg, f.ps, cuda::CudaOptions{}, f.obc);
  const double m = f.cfg.mass_fluid;
  const auto c0c = cpu->particles().count_by_type(), c0g = gpu->particles().count_by_type();
  for (int t = 0; t < kNumTypes; ++t) EXPECT_EQ(c0c[t], c0g[t]) << "type " << t << " at start";
  EXPECT_EQ(cpu->created(), gpu->created());
  const std::uint64_t created0 = gpu->created();  // lattice sites filled at start
  EXPECT_EQ(cpu->open_boundary_counters().n_inactive, gpu->open_boundary_counters().n_inactive);
  EXPECT_EQ(compare(cpu->particles(), gpu->particles()).pos, 0.0);
  const int steps = 300;
  for (int i = 0; i < steps; ++i) {
    const StepReport rc = cpu->step(1.0);
    const StepReport rg = gpu->step(1.0);
    ASSERT_FALSE(rc.failed) << rc.instability.describe();
    ASSERT_FALSE(rg.failed) << rg.instability.describe();
    EXPECT_NEAR(rg.dt, rc.dt, 1e-4 * rc.dt) << "step " << i;
  }
  const ParticleSet& pc = cpu->particles();
  const ParticleSet& pg = gpu->particles();
  const auto cc = pc.count_by_type(), cg = pg.count_by_type();
  const OpenBoundaryCounters oc = cpu->open_boundary_counters(), og = gpu->open_boundary_counters();
  std::printf("[cuda obc] %d steps to t = %.4f s: fluid %zu/%zu inlet %zu/%zu outlet %zu/%zu "
              "inactive %llu/%llu created %llu/%llu removed %llu/%llu (cpu/gpu)\n",
              steps, cpu->time(), cc[0], cg[0], cc[2], cg[2], cc[3], cg[3],
              (unsigned long long)oc.n_inactive, (unsigned long long)og.n_inactive,
              (unsigned long long)cpu->created(), (unsigned long long)gpu->created(),
              (unsigned long long)cpu->removed(), (unsigned long long)gpu->removed());
  EXPECT_GT(gpu->created(), created0);  // refills happened
  EXPECT_GT(gpu->removed(), 0u);        // the outflow has removed particles
  EXPECT_GT(oc.mass_in[0], 0.0);
  for (int t = 0; t < kNumTypes; ++t) EXPECT_LE(count_diff(cc[t], cg[t]), 1) << "type " << t;
  EXPECT_LE(count_diff(oc.n_inactive, og.n_inactive), 1);
  EXPECT_LE(count_diff(cpu->created(), gpu->created()), 1);
  EXPECT_LE(count_diff(cpu->removed(), gpu->removed()), 1);
  for (int k = 0; k < 2; ++k) {
    EXPECT_NEAR(og.mass_in[k], oc.mass_in[k], 1.01 * m) << "zone " << k;
    EXPECT_NEAR(og.mass_out[k], oc.mass_out[k], 1.01 * m) << "zone " << k;
    EXPECT_NEAR(og.du[k], oc.du[k], 1e-4) << "zone " << k;
  }
  EXPECT_NE(oc.du[0], 0.0);  // absorption active
  expect_mass_balance(*cpu, pc, c0c[kFluid], m, "cpu");
  expect_mass_balance(*gpu, pg, c0g[kFluid], m, "gpu");
  // particles held (active + reservoir) = file + created - removed, on each backend
  EXPECT_EQ(pc.size() + oc.n_inactive, f.ps.size() + cpu->created() - cpu->removed());
  EXPECT_EQ(pg.size() + og.n_inactive, f.ps.size() + gpu->created() - gpu->removed());
  const Diff d = compare(pc, pg);
  std::printf("[cuda obc] common %zu, type differs %zu; max |cpu-gpu|: pos %.3g m, vel %.3g m/s, "
              "rho %.3g kg/m^3; du inlet %.3g/%.3g outlet %.3g/%.3g m/s\n",
              d.common, d.type_changed, d.pos, d.vel, d.rho, oc.du[0], og.du[0], oc.du[1], og.du[1]);
  EXPECT_GT(d.common, pc.size() - 10);
  EXPECT_LE(d.type_changed, 2u);
  EXPECT_LT(d.pos, 2e-5);
  EXPECT_LT(d.vel, 2e-3);
  EXPECT_LT(d.rho, 0.05);
}

// Look-ahead batches (the driver's mode) against one step per call: the same states, counters
// and corrections bit for bit (every device reduction is deterministic).
TEST(CudaObc, LookaheadEqualsOneStepMode) {
  SKIP_WITHOUT_DEVICE();
  Flume f = make_wave_current_flume();
  f.cfg.t_end = 0.12;
  f.cfg.dt_out = 0.04;
  cuda::CudaOptions la;
  la.lookahead = true;
  auto a = cuda::make_cuda_solver(f.cfg, f.ps, la, f.obc);
  auto b = cuda::make_cuda_solver(f.cfg, f.ps, cuda::CudaOptions{}, f.obc);
  const double t_stop = f.cfg.t_end * (1.0 - 1e-12);
  int outputs = 0;
  std::uint64_t next_k = 1;
  while (a->time() < t_stop) {
    const StepReport ra = a->step(f.cfg.t_end - a->time());
    const StepReport rb = b->step(f.cfg.t_end - b->time());
    ASSERT_FALSE(ra.failed || rb.failed);
    ASSERT_EQ(ra.dt, rb.dt);
    if (a->time() >= next_k * f.cfg.dt_out - 1e-9 * f.cfg.dt_out) {  // an output time
      next_k = static_cast<std::uint64_t>(std::floor((a->time() + 1e-9 * f.cfg.dt_out) / f.cfg.dt_out)) + 1;
      ++outputs;
      const ParticleSet& pa = a->particles();
      const ParticleSet& pb = b->particles();
      ASSERT_EQ(pa.size(), pb.size());
      EXPECT_EQ(pa.id, pb.id);
      EXPECT_EQ(pa.x, pb.x);
      EXPECT_EQ(pa.vx, pb.vx);
      EXPECT_EQ(pa.vz, pb.vz);
      EXPECT_EQ(pa.rho, pb.rho);
      EXPECT_EQ(a->created(), b->created());
      EXPECT_EQ(a->removed(), b->removed());
      EXPECT_EQ(a->open_boundary_counters().du[1], b->open_boundary_counters().du[1]);
    }
  }
  EXPECT_EQ(a->step_count(), b->step_count());
  EXPECT_EQ(outputs, 3);
}

// A longer run (1.2 s, the wave's second period included): the surface elevation at two gauges
// (x = 0.5, 1.0 m) sampled every 0.05 s on both backends; RMSE(gpu - cpu) / max|eta_cpu| below
// 0.5 % (paper Eq. 33's normalisation). Individual positions decorrelate by now; the free
// surface, an integral of many particles, must not.
TEST(CudaObc, SurfaceGaugesMatchCpu) {
  SKIP_WITHOUT_DEVICE();
  Flume f = make_wave_current_flume();
  auto cpu = make_cpu_solver(f.cfg, f.ps, f.obc);
  auto gpu = cuda::make_cuda_solver(f.cfg, f.ps, cuda::CudaOptions{}, f.obc);
  const double xs[2] = {0.5, 1.0};
  std::vector<double> ec[2], eg[2];
  const double dt_s = 0.05, t_end = 1.2;
  for (int k = 1; k * dt_s <= t_end + 1e-9; ++k) {
    const double tk = k * dt_s;
    while (cpu->time() < tk - 1e-12) ASSERT_FALSE(cpu->step(tk - cpu->time()).failed);
    while (gpu->time() < tk - 1e-12) ASSERT_FALSE(gpu->step(tk - gpu->time()).failed);
    for (int g = 0; g < 2; ++g) {
      ec[g].push_back(surface_eta(cpu->particles(), f.cfg, xs[g]));
      eg[g].push_back(surface_eta(gpu->particles(), f.cfg, xs[g]));
    }
  }
  for (int g = 0; g < 2; ++g) {
    double se = 0, peak = 0;
    for (std::size_t i = 0; i < ec[g].size(); ++i) {
      ASSERT_TRUE(std::isfinite(ec[g][i]) && std::isfinite(eg[g][i]));
      se += (eg[g][i] - ec[g][i]) * (eg[g][i] - ec[g][i]);
      peak = std::max(peak, std::fabs(ec[g][i]));
    }
    const double rmse = std::sqrt(se / ec[g].size()) / peak;
    std::printf("[cuda obc] gauge x = %.1f m: %zu samples, max |eta_cpu| %.4f m, RMSE(gpu-cpu)/max "
                "%.4f %%\n", xs[g], ec[g].size(), peak, 100 * rmse);
    // the wave has arrived (amplitude 1 cm, ramped over the first period: measured on an H200,
    // 2026-12-12, 6.0 mm at x = 0.5 m and 1.6 mm at x = 1 m by t = 1.2 s)
    EXPECT_GT(peak, 0.001);
    EXPECT_LT(rmse, 0.005);
  }
}
