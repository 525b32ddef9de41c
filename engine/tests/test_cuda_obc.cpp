// CUDA backend with open boundaries: a short flume with a regular wave on a following current,
// Flather absorption at both buffers and a damping zone (vertical component), run on the CPU
// and the GPU from the same particles. Checks particle counts, created/removed, the exact mass
// balance on each backend, the fields matched by id, the absorbing corrections; that the
// look-ahead batches give the one-step result bit for bit; and, over a longer run, that a
// surface gauge (kernel mass sum, postproc's method) agrees; the compact index lists of the
// mDBC and buffer kernels reach every boundary and buffer particle; the in-run probes
// (sample_probes) equal the host's evaluation of the same state and the CPU's series, with the
// look-ahead batches stopping at the probe times; the split ghost-node gathers of mDBC and the
// buffers (CudaOptions::ghost = 16) against the one-thread path (CudaGhost.*). Skipped without a
// CUDA device.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <vector>

#include "backend/cpu/solver_cpu.h"
#include "backend/cuda/solver_cuda.h"
#include "neighbour/cell_list.h"
#include "physics/kernel_wendland.h"
#include "physics/probe.h"
#include "test_util.h"

using namespace wcf;

namespace {

// The garbage density (rho - rho0; rho = 1300 kg/m^3) the list tests put on every boundary and
// buffer particle: a kernel that skips one leaves it there.
constexpr float kGarbageDev = 300.f;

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
  const int nb = 8;
  test::open_flume(c, g, nb);
  c.t_end = 100;
  c.dt_out = 100;
  c.inlet_absorption = true;
  c.outlet_absorption = true;
  c.absorption_strip = 0.3;  // Ws / 2 = 6 dp
  c.absorption_tau = 0.1 * g.length / std::sqrt(c.gravity * d);
  c.outlet_strip_end = c.outlet_x;  // the strip next to the outlet
  c.outlet_absorption_tau = c.absorption_tau;
  c.damping = true;
  c.damping_x0 = 1.4;
  c.damping_x1 = 2.0;
  c.damping_beta = 20.0;
  c.damping_x = false;
  c.damping_z = true;
  std::uint32_t id = 0;
  test::open_flume_lattice(f.ps, id, c, g, U, 5);
  // linear dispersion omega^2 = g k tanh(k d)
  const double om = 2.0 * M_PI / T;
  double k = om * om / c.gravity;
  for (int it = 0; it < 50; ++it) k = om * om / (c.gravity * std::tanh(k * d));
  InletSeries& s = f.obc.inlet;
  s.still_water_level = d;
  s.n_sections = 1;
  s.n_heights = 3;
  s.x_sections = {-0.5 * nb * dp};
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
    if (a.type[i] != kBoundary) d.rho = std::max(d.rho, std::fabs(double(a.rho_dev[i]) - b.rho_dev[j]));
  }
  return d;
}

// n steps of each backend side by side; a failed step ends the test (fatal failure).
void step_both(Solver& cpu, Solver& gpu, int n) {
  for (int i = 0; i < n; ++i) {
    const StepReport rc = cpu.step(1.0);
    const StepReport rg = gpu.step(1.0);
    ASSERT_FALSE(rc.failed) << rc.instability.describe();
    ASSERT_FALSE(rg.failed) << rg.instability.describe();
  }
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
// fluid densities 5e-4 kg/m^3 (0.05 with float32 rho; with rho - rho0 an H100 measured 1.6e-5,
// 2026-12-14); Flather corrections 1e-4 m/s. The GPU contracts FMAs and sums neighbours in
// another grouping (see CudaLoop.ParityWithCpu: 1e-6 m after 50 steps of a tank).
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
  EXPECT_LT(d.rho, 5e-4);
}

// The same flume with inlet.dat format 2 and the outlet's strip ahead of the outlet (ending at
// the damping zone's start, 1.4 m, with its own low pass): the strip targets (the theory over
// each strip, here the inlet's wave a quarter period later and half of it) go through the
// per-evaluation frame kernel; the Flather corrections and the fields agree as above.
TEST(CudaObc, StripTargetsAndAnOutletStripAheadMatchCpu) {
  SKIP_WITHOUT_DEVICE();
  Flume f = make_wave_current_flume();
  f.cfg.outlet_strip_end = f.cfg.damping_x0;
  f.cfg.outlet_absorption_tau = 0.5;
  InletSeries& s = f.obc.inlet;
  const double d = f.cfg.still_water_level;
  s.strip_width = f.cfg.absorption_strip;
  s.outlet_strip_end = f.cfg.outlet_strip_end;
  for (std::size_t r = 0; r < s.t.size(); ++r) {
    const float later = s.zs[std::min(r + 25, s.t.size() - 1)];
    s.zs_strip.push_back(later);
    s.zs_outlet_strip.push_back(float(d + 0.5 * (s.zs[r] - d)));
  }
  auto cpu = make_cpu_solver(f.cfg, f.ps, f.obc);
  auto gpu = cuda::make_cuda_solver(f.cfg, f.ps, cuda::CudaOptions{}, f.obc);
  step_both(*cpu, *gpu, 300);
  if (HasFatalFailure()) return;
  const OpenBoundaryCounters oc = cpu->open_boundary_counters(), og = gpu->open_boundary_counters();
  for (int k = 0; k < 2; ++k) {
    EXPECT_NEAR(og.eta_raw[k], oc.eta_raw[k], 1e-5) << "zone " << k;
    EXPECT_NEAR(og.du[k], oc.du[k], 1e-4) << "zone " << k;
  }
  EXPECT_NE(oc.du[1], 0.0);
  const Diff dd = compare(cpu->particles(), gpu->particles());
  std::printf("[cuda obc, strips] max |cpu-gpu|: pos %.3g m, vel %.3g m/s; eta_raw outlet %.4g/%.4g m, "
              "du outlet %.4g/%.4g m/s\n", dd.pos, dd.vel, oc.eta_raw[1], og.eta_raw[1], oc.du[1], og.du[1]);
  EXPECT_LT(dd.pos, 2e-5);
  EXPECT_LT(dd.vel, 2e-3);
}

// open_boundary.inlet_vertical_velocity = continuity: the inlet series rebuilt with two
// sections (the wave's phase k x at each) so the buffer's w = -int du/dx dz is not 0; both
// backends impose it through the same physics/open_boundary.h function and agree as above.
TEST(CudaObc, InletVerticalVelocityFromContinuityMatchesCpu) {
  SKIP_WITHOUT_DEVICE();
  Flume f = make_wave_current_flume();
  f.cfg.inlet_w_continuity = true;
  const double d = f.cfg.still_water_level, dp = f.cfg.dp, U = 0.1, a = 0.01, T = 1.0;
  const double om = 2.0 * M_PI / T;
  double k = om * om / f.cfg.gravity;
  for (int it = 0; it < 50; ++it) k = om * om / (f.cfg.gravity * std::tanh(k * d));
  InletSeries& s = f.obc.inlet;
  s.n_sections = 2;
  s.x_sections = {-6.0 * dp, -2.0 * dp};
  s.zs.clear();
  s.u.clear();
  // No ramp: the 300 steps below cover 0.18 s, over which a ramp of one period would leave w at a
  // few 1e-4 m/s, too small for the comparison to mean anything.
  for (int r = 0; r < s.n_rows; ++r) {
    const double t = s.t[r];
    for (double xs : s.x_sections) {
      const double ph = std::sin(om * t - k * xs);
      s.zs.push_back(float(d + a * ph));
      for (double zh : s.heights)
        s.u.push_back(float(U + a * om * std::cosh(k * zh) / std::sinh(k * d) * ph));
    }
  }
  auto cpu = make_cpu_solver(f.cfg, f.ps, f.obc);
  auto gpu = cuda::make_cuda_solver(f.cfg, f.ps, cuda::CudaOptions{}, f.obc);
  // w follows cos(om t - k x) and passes a node near the last step, so its largest value over
  // the run (a om sinh(k z) / sinh(k d) cos(k x) at the start: about 0.05 m/s at the top rows)
  // is what shows the buffer moves vertically.
  float wmax = 0.f;
  for (int i = 0; i < 300; ++i) {
    step_both(*cpu, *gpu, 1);
    if (HasFatalFailure()) return;
    const ParticleSet& p = cpu->particles();
    for (std::size_t j = 0; j < p.size(); ++j)
      if (p.type[j] == kInlet) wmax = std::max(wmax, std::fabs(p.vz[j]));
  }
  EXPECT_GT(wmax, 0.4 * a * om);
  const ParticleSet& pc = cpu->particles();
  const Diff dd = compare(pc, gpu->particles());
  std::printf("[cuda obc, inlet w] max |w| in the inlet buffer over the run %.4g m/s; max |cpu-gpu|: pos %.3g m, "
              "vel %.3g m/s, rho %.3g kg/m^3\n", wmax, dd.pos, dd.vel, dd.rho);
  EXPECT_LT(dd.pos, 2e-5);
  EXPECT_LT(dd.vel, 2e-3);
  EXPECT_LT(dd.rho, 5e-4);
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
      EXPECT_EQ(pa.rho_dev, pb.rho_dev);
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

namespace {

// The probes of the flume: wet eta gauges (one in the damping zone), velocity probes at mid
// depth and near the bed, and two dry ones (NaN): eta in the outlet buffer 0.15 m > 2h beyond
// the last fluid, velocity 0.3 m > 2h above the still surface.
std::vector<ProbeSpec> flume_probes() {
  auto eta = [](const char* n, double x) { return ProbeSpec{n, ProbeSpec::Kind::eta, x, 0.0}; };
  auto vel = [](const char* n, double x, double z) {
    return ProbeSpec{n, ProbeSpec::Kind::velocity, x, z};
  };
  return {eta("e025", 0.25), eta("e050", 0.5), eta("e100", 1.0), eta("e170", 1.7),
          vel("v_mid", 0.5, 0.15), vel("v_bed", 1.0, 0.05), vel("v_up", 1.2, 0.2),
          eta("e_dry", 2.15), vel("v_dry", 1.0, 0.6)};
}

// The CPU backend's sample_probes on a particle set (physics/probe.h; the same cell list).
std::vector<double> host_probes(const RunConfig& c, const ParticleSet& ps,
                                const std::vector<ProbeSpec>& probes) {
  CellList cells;
  cells.configure_support(c.domain_xmin, c.domain_xmax, c.domain_zmin, c.domain_zmax, 2.0 * c.h, 1);
  cells.build(ps.x.data(), ps.z.data(), ps.size());
  const ProbeCloud pc = probe_cloud(ps, c.mass_fluid, c.rho0, cells.view());
  const WendlandKernel2D k = WendlandKernel2D::make(c.h);
  const ProbeMethod pm;
  std::vector<double> out;
  for (const ProbeSpec& p : probes) {
    if (p.kind == ProbeSpec::Kind::eta) {
      out.push_back(probe_surface(pc, k, p.x, c.dp, c.rho0, pm) - c.still_water_level);
    } else {
      const ProbeVelocity v = probe_velocity(pc, k, p.x, p.z, pm.det_min);
      out.push_back(v.u);
      out.push_back(v.w);
    }
  }
  return out;
}

// Index of each probe's first value in sample_probes' output.
std::vector<std::size_t> value_offsets(const std::vector<ProbeSpec>& probes) {
  std::vector<std::size_t> o;
  std::size_t n = 0;
  for (const ProbeSpec& p : probes) {
    o.push_back(n);
    n += static_cast<std::size_t>(p.values());
  }
  return o;
}

struct ProbeRow {
  std::uint64_t step;
  double t;
  std::vector<double> v;
};

// The driver's loop (app/simulation.cpp run_case): dt_limit = t_end - t, a sample at t = 0 and
// after every step that reaches or crosses the next j * probe_dt (tolerance 1e-9 probe_dt).
std::vector<ProbeRow> run_with_probes(Solver& s, const RunConfig& c,
                                      const std::vector<ProbeSpec>& probes) {
  std::vector<ProbeRow> rows;
  const double tol = 1e-9 * c.probe_dt, t_stop = c.t_end * (1.0 - 1e-12);
  std::uint64_t next = 0;
  auto sample = [&]() {
    const double t = s.time();
    if (t < next * c.probe_dt - tol) return;
    ProbeRow r{s.step_count(), t, {}};
    s.sample_probes(probes, r.v);
    rows.push_back(r);
    next = static_cast<std::uint64_t>(std::floor((t + tol) / c.probe_dt)) + 1;
  };
  sample();
  while (s.time() < t_stop) {
    const StepReport rep = s.step(c.t_end - s.time());
    if (rep.failed) {
      ADD_FAILURE() << s.name() << ": " << rep.instability.describe();
      break;
    }
    sample();
  }
  return rows;
}

}  // namespace

// The compact index lists (boundary slots for mDBC, buffer slots for buffer_impose) cover every
// particle they must: a state after 20 steps (slots sorted by cell, buffers refilled) gets
// garbage densities (1300 kg/m^3) on every boundary and buffer particle and garbage velocities
// (7 m/s) on the buffers, is restored into both backends, and one force evaluation (buffer
// conditions imposed, then mDBC) must overwrite all of them as the CPU does: densities by id
// within 2e-4 kg/m^3 (float sums in another order, as Cuda.ForceEvaluationMatchesCpu's 1e-4 for
// mDBC; an H100 measured 6.7e-6 with rho - rho0, 2026-12-14; the garbage is 300 kg/m^3 off),
// buffer velocities within 1e-5 m/s.
TEST(CudaObc, CompactListsReachEveryBoundaryAndBufferParticle) {
  SKIP_WITHOUT_DEVICE();
  Flume f = make_wave_current_flume();
  auto gpu = cuda::make_cuda_solver(f.cfg, f.ps, cuda::CudaOptions{}, f.obc);
  auto cpu = make_cpu_solver(f.cfg, f.ps, f.obc);
  for (int i = 0; i < 20; ++i) ASSERT_FALSE(gpu->step(1.0).failed);
  SolverState st;
  gpu->save(st);
  std::size_t n_bnd = 0, n_buf = 0;
  for (std::size_t i = 0; i < st.active.size(); ++i) {
    const std::uint8_t t = st.active.type[i];
    if (t == kBoundary) ++n_bnd;
    if (t == kInlet || t == kOutlet) {
      ++n_buf;
      st.active.vx[i] = 7.f;
      st.active.vz[i] = 7.f;
    }
    if (t != kFluid) st.active.rho_dev[i] = kGarbageDev;
  }
  ASSERT_GT(n_bnd, 100u);
  ASSERT_GT(n_buf, 100u);
  gpu->restore(st);
  cpu->restore(st);
  InteractionFields fg, fc;
  gpu->evaluate_forces(fg);
  cpu->evaluate_forces(fc);
  const ParticleSet& pg = gpu->particles();
  const ParticleSet& pc = cpu->particles();
  ASSERT_EQ(pg.size(), pc.size());
  ASSERT_EQ(fg.rho_dev.size(), pg.size());
  ASSERT_EQ(fc.rho_dev.size(), pc.size());
  std::map<std::uint32_t, std::size_t> at;
  for (std::size_t i = 0; i < pc.size(); ++i) at[pc.id[i]] = i;
  double d_rho = 0, d_v = 0;
  std::size_t left = 0, checked = 0;
  for (std::size_t i = 0; i < pg.size(); ++i) {
    const std::uint8_t t = pg.type[i];
    if (t == kFluid) continue;
    const std::size_t j = at.at(pg.id[i]);
    ASSERT_EQ(pc.type[j], t);
    ++checked;
    if (fg.rho_dev[i] == kGarbageDev) ++left;
    d_rho = std::max(d_rho, std::fabs(double(fg.rho_dev[i]) - fc.rho_dev[j]));
    if (t != kBoundary) {
      if (pg.vx[i] == 7.f) ++left;
      d_v = std::max({d_v, double(std::fabs(pg.vx[i] - pc.vx[j])), double(std::fabs(pg.vz[i] - pc.vz[j]))});
    }
  }
  std::printf("[cuda lists] %zu boundary + %zu buffer particles: max |gpu-cpu| rho %.3g kg/m^3, "
              "buffer v %.3g m/s; %zu not reached\n", n_bnd, n_buf, d_rho, d_v, left);
  EXPECT_EQ(checked, n_bnd + n_buf);
  EXPECT_EQ(left, 0u);
  EXPECT_LT(d_rho, 2e-4);
  EXPECT_LT(d_v, 1e-5);
}

// sample_probes on the device equals the host's evaluation of physics/probe.h on the state the
// device hands back (particles(), the same slots, so the same cell list order): at t = 0 and
// after 100 steps (one step per call). The only difference is float/double rounding (FMA
// contraction on the device): eta within 1e-6 m (4e-5 dp), u, w within 1e-5 m/s; NaN exactly
// where the host has NaN (the two dry probes). At t = 0 the CPU backend's own sample_probes
// (the same particles) is compared with the same bounds.
TEST(CudaProbes, SampleEqualsHostEvaluationOfTheSameState) {
  SKIP_WITHOUT_DEVICE();
  Flume f = make_wave_current_flume();
  const std::vector<ProbeSpec> probes = flume_probes();
  const std::vector<std::size_t> off = value_offsets(probes);
  auto gpu = cuda::make_cuda_solver(f.cfg, f.ps, cuda::CudaOptions{}, f.obc);
  auto cpu = make_cpu_solver(f.cfg, f.ps, f.obc);
  ASSERT_TRUE(gpu->supports_probes());
  auto expect_close = [&](const std::vector<double>& a, const std::vector<double>& b,
                          const char* what) {
    ASSERT_EQ(a.size(), b.size()) << what;
    for (std::size_t p = 0; p < probes.size(); ++p)
      for (int k = 0; k < probes[p].values(); ++k) {
        const double x = a[off[p] + k], y = b[off[p] + k];
        const double tol = probes[p].kind == ProbeSpec::Kind::eta ? 1e-6 : 1e-5;
        EXPECT_EQ(std::isnan(x), std::isnan(y)) << what << " probe " << probes[p].name;
        if (!std::isnan(x) && !std::isnan(y))
          EXPECT_NEAR(x, y, tol) << what << " probe " << probes[p].name << " value " << k;
      }
  };
  std::vector<double> g0, c0;
  gpu->sample_probes(probes, g0);
  cpu->sample_probes(probes, c0);
  const std::vector<double> h0 = host_probes(f.cfg, gpu->particles(), probes);
  expect_close(g0, h0, "t = 0, gpu vs host");
  expect_close(g0, c0, "t = 0, gpu vs cpu");
  for (int i = 0; i < 100; ++i) ASSERT_FALSE(gpu->step(1.0).failed);
  std::vector<double> g1;
  gpu->sample_probes(probes, g1);
  const std::vector<double> h1 = host_probes(f.cfg, gpu->particles(), probes);
  expect_close(g1, h1, "step 100, gpu vs host");
  // the test's own premises: wet probes finite, dry ones NaN (host values)
  for (std::size_t p = 0; p < probes.size(); ++p) {
    const bool dry = probes[p].name.find("dry") != std::string::npos;
    EXPECT_EQ(std::isnan(h1[off[p]]), dry) << probes[p].name;
  }
  std::printf("[cuda probes] step 100: eta(0.5) gpu %.7f host %.7f m; u(0.5, 0.15) gpu %.7f host "
              "%.7f m/s\n", g1[off[1]], h1[off[1]], g1[off[4]], h1[off[4]]);
}

// The driver's loop on both backends, the GPU in look-ahead mode (batches of device steps that
// must stop at every probe time j * probe_dt, here 0.02 s, besides the outputs every 0.1 s):
// 0.3 s of the flume, 16 rows. The same number of rows at exactly the same step indices, times
// within 1e-6 s; per probe RMSE(gpu - cpu) <= 0.5 % of max |cpu| (eta: of max |eta|; velocity:
// u and w of max |(u, w)|), with a floor of 1e-5 m (m/s) for near-still series, as
// CudaObc.SurfaceGaugesMatchCpu; NaN where the CPU has NaN. And sampling changes nothing: the
// GPU's final state equals bit for bit that of a look-ahead run without probes.
TEST(CudaProbes, LookaheadSeriesMatchesCpu) {
  SKIP_WITHOUT_DEVICE();
  Flume f = make_wave_current_flume();
  f.cfg.t_end = 0.3;
  f.cfg.dt_out = 0.1;
  f.cfg.probes_file = "probes.csv";
  f.cfg.probe_dt = 0.02;
  const std::vector<ProbeSpec> probes = flume_probes();
  const std::vector<std::size_t> off = value_offsets(probes);
  cuda::CudaOptions la;
  la.lookahead = true;
  auto gpu = cuda::make_cuda_solver(f.cfg, f.ps, la, f.obc);
  auto cpu = make_cpu_solver(f.cfg, f.ps, f.obc);
  const std::vector<ProbeRow> rg = run_with_probes(*gpu, f.cfg, probes);
  const std::vector<ProbeRow> rc = run_with_probes(*cpu, f.cfg, probes);
  ASSERT_EQ(rc.size(), 16u);
  ASSERT_EQ(rg.size(), rc.size());
  for (std::size_t i = 0; i < rc.size(); ++i) {
    EXPECT_EQ(rg[i].step, rc[i].step) << "row " << i;
    EXPECT_NEAR(rg[i].t, rc[i].t, 1e-6) << "row " << i;
  }
  for (std::size_t p = 0; p < probes.size(); ++p) {
    const int nv = probes[p].values();
    double peak = 0;
    for (const ProbeRow& r : rc) {
      double m2 = 0;
      for (int k = 0; k < nv; ++k) m2 += r.v[off[p] + k] * r.v[off[p] + k];
      if (std::isfinite(m2)) peak = std::max(peak, std::sqrt(m2));
    }
    const double tol = std::max(0.005 * peak, 1e-5);
    for (int k = 0; k < nv; ++k) {
      double se = 0;
      std::size_t n = 0;
      for (std::size_t i = 0; i < rc.size(); ++i) {
        const double a = rg[i].v[off[p] + k], b = rc[i].v[off[p] + k];
        EXPECT_EQ(std::isnan(a), std::isnan(b)) << probes[p].name << " row " << i;
        if (std::isnan(a) || std::isnan(b)) continue;
        se += (a - b) * (a - b);
        ++n;
      }
      const double rmse = n ? std::sqrt(se / n) : 0.0;
      std::printf("[cuda probes] %-6s value %d: %zu samples, max |cpu| %.4g, RMSE(gpu-cpu) %.3g "
                  "(tolerance %.3g)\n", probes[p].name.c_str(), k, n, peak, rmse, tol);
      EXPECT_LE(rmse, tol) << probes[p].name << " value " << k;
    }
  }
  // a look-ahead run without probes (no probe stops) ends in the same state, bit for bit
  RunConfig plain = f.cfg;
  plain.probes_file.clear();
  plain.probe_dt = 0;
  auto ref = cuda::make_cuda_solver(plain, f.ps, la, f.obc);
  const double t_stop = plain.t_end * (1.0 - 1e-12);
  while (ref->time() < t_stop) ASSERT_FALSE(ref->step(plain.t_end - ref->time()).failed);
  EXPECT_EQ(ref->step_count(), gpu->step_count());
  const ParticleSet& pa = gpu->particles();
  const ParticleSet& pb = ref->particles();
  ASSERT_EQ(pa.size(), pb.size());
  EXPECT_EQ(pa.id, pb.id);
  EXPECT_EQ(pa.x, pb.x);
  EXPECT_EQ(pa.z, pb.z);
  EXPECT_EQ(pa.vx, pb.vx);
  EXPECT_EQ(pa.rho_dev, pb.rho_dev);
}

namespace {

// Boundary and buffer particles of a state by id: (type, rho - rho0, vx, vz).
struct Listed {
  std::uint8_t type;
  float rho, vx, vz;
};
std::map<std::uint32_t, Listed> listed_by_id(const ParticleSet& ps, const std::vector<float>& dev) {
  std::map<std::uint32_t, Listed> m;
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.type[i] != kFluid) m[ps.id[i]] = Listed{ps.type[i], dev[i], ps.vx[i], ps.vz[i]};
  return m;
}

cuda::CudaOptions ghost_layout(int threads) {
  cuda::CudaOptions o;
  o.ghost = threads;
  return o;
}

}  // namespace

// The split ghost-node gathers (CudaOptions::ghost = 16: the candidates' terms computed by 16
// threads, added by one in the one-thread order) against the one-thread path (ghost = 1) on the
// same state: the flume after 20 steps, garbage on every boundary and buffer particle (rho 1300
// kg/m^3, buffer v 7 m/s) as CudaObc.CompactListsReachEveryBoundaryAndBufferParticle, restored
// into both, one force evaluation (buffer conditions, then mDBC). Both must overwrite every
// listed particle; densities by id within 1e-3 kg/m^3 (the same operations in the same order:
// equal unless the compiler contracts a multiply-add differently in the two kernels, the
// CPU/GPU bound of Cuda.ForceEvaluationMatchesCpu; the garbage is 300 kg/m^3 off), imposed
// buffer velocities within 1e-6 m/s (the same function of the same position).
TEST(CudaGhost, SplitEqualsOneThreadOnTheSameState) {
  SKIP_WITHOUT_DEVICE();
  Flume f = make_wave_current_flume();
  auto one = cuda::make_cuda_solver(f.cfg, f.ps, ghost_layout(1), f.obc);
  auto split = cuda::make_cuda_solver(f.cfg, f.ps, ghost_layout(16), f.obc);
  for (int i = 0; i < 20; ++i) ASSERT_FALSE(one->step(1.0).failed);
  SolverState st;
  one->save(st);
  std::size_t n_bnd = 0, n_buf = 0;
  for (std::size_t i = 0; i < st.active.size(); ++i) {
    const std::uint8_t t = st.active.type[i];
    if (t == kBoundary) ++n_bnd;
    if (t == kInlet || t == kOutlet) {
      ++n_buf;
      st.active.vx[i] = 7.f;
      st.active.vz[i] = 7.f;
    }
    if (t != kFluid) st.active.rho_dev[i] = kGarbageDev;
  }
  ASSERT_GT(n_bnd, 100u);
  ASSERT_GT(n_buf, 100u);
  one->restore(st);
  split->restore(st);
  InteractionFields f1, f9;
  one->evaluate_forces(f1);
  split->evaluate_forces(f9);
  const auto m1 = listed_by_id(one->particles(), f1.rho_dev);
  const auto m9 = listed_by_id(split->particles(), f9.rho_dev);
  ASSERT_EQ(m1.size(), n_bnd + n_buf);
  ASSERT_EQ(m9.size(), n_bnd + n_buf);
  double d_rho = 0, d_v = 0;
  std::size_t left = 0, equal = 0;
  for (const auto& [id, a] : m1) {
    const auto it = m9.find(id);
    ASSERT_NE(it, m9.end()) << "id " << id;
    const Listed& b = it->second;
    ASSERT_EQ(a.type, b.type) << "id " << id;
    if (a.rho == kGarbageDev) ++left;
    if (b.rho == kGarbageDev) ++left;
    d_rho = std::max(d_rho, std::fabs(double(a.rho) - b.rho));
    equal += a.rho == b.rho;
    if (a.type != kBoundary) {
      if (a.vx == 7.f || b.vx == 7.f || a.vz == 7.f || b.vz == 7.f) ++left;
      d_v = std::max({d_v, double(std::fabs(a.vx - b.vx)), double(std::fabs(a.vz - b.vz))});
    }
  }
  std::printf("[cuda ghost] %zu boundary + %zu buffer particles, split (16) vs one thread: max "
              "|d rho| %.3g kg/m^3 (%zu densities equal), buffer |d v| %.3g m/s; %zu not written\n",
              n_bnd, n_buf, d_rho, equal, d_v, left);
  EXPECT_EQ(left, 0u);
  EXPECT_LE(d_rho, 1e-3);
  EXPECT_LT(d_v, 1e-6);
}

// A run with each layout: 60 steps of the flume (open boundaries with refilling, mDBC bed).
// The split layout is deterministic: a second split run equals the first bit for bit. Against
// the one-thread run (equal sums, or multiply-adds contracted differently, grown over the
// steps): the same
// particles (ids and types; at most 2 differ, a crossing decided a step apart) and boundary and
// buffer densities by id within 1e-3 relative; every boundary and buffer density in
// [rho_min, rho_max] (written by the kernels: mDBC gives >= rho0, the buffers are clamped).
TEST(CudaGhost, SplitRunMatchesOneThreadRun) {
  SKIP_WITHOUT_DEVICE();
  Flume f = make_wave_current_flume();
  auto one = cuda::make_cuda_solver(f.cfg, f.ps, ghost_layout(1), f.obc);
  auto split = cuda::make_cuda_solver(f.cfg, f.ps, ghost_layout(16), f.obc);
  auto again = cuda::make_cuda_solver(f.cfg, f.ps, cuda::CudaOptions{}, f.obc);  // default: 16
  const int steps = 60;
  for (int i = 0; i < steps; ++i) {
    ASSERT_FALSE(one->step(1.0).failed);
    ASSERT_FALSE(split->step(1.0).failed);
    ASSERT_FALSE(again->step(1.0).failed);
  }
  const ParticleSet& p1 = one->particles();
  const ParticleSet& p9 = split->particles();
  const ParticleSet& pa = again->particles();
  ASSERT_EQ(p9.size(), pa.size());
  EXPECT_EQ(p9.id, pa.id);
  EXPECT_EQ(p9.x, pa.x);
  EXPECT_EQ(p9.z, pa.z);
  EXPECT_EQ(p9.vx, pa.vx);
  EXPECT_EQ(p9.rho_dev, pa.rho_dev);
  const auto m1 = listed_by_id(p1, p1.rho_dev);
  const auto m9 = listed_by_id(p9, p9.rho_dev);
  std::size_t n_bnd = 0, n_buf = 0, missing = 0, out_of_range = 0;
  double rel = 0;
  for (const auto& [id, a] : m1) {
    const auto it = m9.find(id);
    if (it == m9.end() || it->second.type != a.type) {
      ++missing;
      continue;
    }
    (a.type == kBoundary ? n_bnd : n_buf) += 1;
    const float b = it->second.rho;
    for (float r : {a.rho, b})
      if (!(f.cfg.rho0 + r >= f.cfg.rho_min && f.cfg.rho0 + r <= f.cfg.rho_max)) ++out_of_range;
    rel = std::max(rel, std::fabs(double(a.rho) - b) / (f.cfg.rho0 + a.rho));
  }
  std::printf("[cuda ghost] %d steps: %zu boundary + %zu buffer particles in both runs (%zu not), "
              "max relative |d rho| split vs one thread %.3g\n",
              steps, n_bnd, n_buf, missing, rel);
  EXPECT_GT(n_bnd, 100u);
  EXPECT_GT(n_buf, 100u);
  EXPECT_LE(missing + (m9.size() > m1.size() ? m9.size() - m1.size() : 0), 2u);
  EXPECT_EQ(out_of_range, 0u);
  EXPECT_LT(rel, 1e-3);
  const Diff d = compare(p1, p9);  // all particles: the same ones, at most 2 apart
  EXPECT_GE(d.common + 2, p1.size());
  EXPECT_LE(d.type_changed, 2u);
}
