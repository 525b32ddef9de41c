// CUDA backend, the whole time loop: parity with the CPU backend field by field, the
// look-ahead batches against one-step mode (bit for bit), the guards (same particle, step and
// fault as the CPU) and `run_case --backend cuda` end to end. Skipped without a CUDA device.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include "app/simulation.h"
#include "backend/cpu/solver_cpu.h"
#include "backend/cuda/solver_cuda.h"
#include "io/snapshot.h"
#include "physics/guards.h"
#include "test_util.h"

using namespace wcf;
namespace fs = std::filesystem;

namespace {

#define SKIP_WITHOUT_DEVICE() \
  if (!cuda::device_available()) GTEST_SKIP() << "no CUDA device"

// Largest differences between two states, matched by id.
struct FieldDiff {
  double pos = 0, vel = 0, rho_fluid = 0, rho_boundary = 0;
  std::size_t missing = 0;
};

FieldDiff compare(const ParticleSet& a, const ParticleSet& b) {
  std::map<std::uint32_t, std::size_t> at;
  for (std::size_t i = 0; i < b.size(); ++i) at[b.id[i]] = i;
  FieldDiff d;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const auto it = at.find(a.id[i]);
    if (it == at.end() || b.type[it->second] != a.type[i]) {
      ++d.missing;
      continue;
    }
    const std::size_t j = it->second;
    d.pos = std::max({d.pos, std::fabs(a.x[i] - b.x[j]), std::fabs(a.z[i] - b.z[j])});
    d.vel = std::max({d.vel, double(std::fabs(a.vx[i] - b.vx[j])), double(std::fabs(a.vz[i] - b.vz[j]))});
    const double dr = std::fabs(double(a.rho_dev[i]) - b.rho_dev[j]);
    if (a.type[i] == kBoundary)
      d.rho_boundary = std::max(d.rho_boundary, dr);
    else
      d.rho_fluid = std::max(d.rho_fluid, dr);
  }
  if (a.size() != b.size()) d.missing += a.size() > b.size() ? a.size() - b.size() : b.size() - a.size();
  return d;
}

}  // namespace

// Same case, same number of steps on both backends: every field agrees within float rounding
// carried through the steps. Tolerances (50 steps, 3350 particles, dp = 0.02 m, |v| <= 0.14 m/s,
// hydrostatic density range 10 kg/m^3): positions 1e-6 m (5e-5 dp), velocities 1e-4 m/s,
// fluid densities 2e-4 kg/m^3, boundary densities 5e-4 kg/m^3 (mDBC near the free surface
// divides float sums by a determinant down to 1e-3), each dt 1e-5 relative, pairs 1e-5 relative.
// The density bounds were 0.01 and 0.2 with float32 rho; with rho - rho0 an H100 measured at most
// 6.7e-6 fluid and 1.1e-5 boundary over the five combinations (2026-12-14, gtest-cuda.log in
// docs/data/gpu-h100/gpu-check-2026-12-14-rhodev), the bounds ~30x and ~45x those.
TEST(CudaLoop, ParityWithCpu) {
  SKIP_WITHOUT_DEVICE();
  struct Combo {
    EosKind eos;
    BoundaryKind bc;
    DiffusionKind ddt;
    int gather;  // GPU gather: 3 = row split, 1 = one thread per particle (both are tested)
    int reach;   // cell reach of both backends (4 is both backends' default)
    int packed = 0;  // GPU neighbour loads: 0 the default, 2 packed records (CudaOptions::packed)
    bool mdbc_corrector = true;  // mDBC also at the corrector (RunConfig::mdbc_corrector)
  };
  const Combo combos[] = {// the 3-row split and the plain gather over the 3 x 3 stencil of 2h cells
                          {EosKind::morris, BoundaryKind::mdbc, DiffusionKind::fourtakas, 3, 1},
                          {EosKind::morris, BoundaryKind::mdbc, DiffusionKind::fourtakas, 1, 1},
                          {EosKind::tait, BoundaryKind::dbc, DiffusionKind::fourtakas, 3, 1},
                          {EosKind::tait, BoundaryKind::dbc, DiffusionKind::fourtakas, 1, 1},
                          {EosKind::tait, BoundaryKind::mdbc, DiffusionKind::none, 3, 1},
                          // the 5-row split and the plain gather over the 5 x 5 stencil of h cells
                          {EosKind::morris, BoundaryKind::mdbc, DiffusionKind::fourtakas, 3, 2},
                          {EosKind::tait, BoundaryKind::dbc, DiffusionKind::fourtakas, 1, 2},
                          // the 9-row split and the plain gather (the default) over the 9 x 9
                          // stencil of h/2 cells
                          {EosKind::morris, BoundaryKind::mdbc, DiffusionKind::fourtakas, 3, 4},
                          {EosKind::morris, BoundaryKind::mdbc, DiffusionKind::fourtakas, 1, 4},
                          {EosKind::tait, BoundaryKind::dbc, DiffusionKind::fourtakas, 1, 4},
                          // the packed neighbour records, in both gather layouts
                          {EosKind::morris, BoundaryKind::mdbc, DiffusionKind::fourtakas, 1, 4, 2},
                          {EosKind::tait, BoundaryKind::dbc, DiffusionKind::fourtakas, 3, 1, 2},
                          // mDBC at the predictor only (the default: at both half steps)
                          {EosKind::morris, BoundaryKind::mdbc, DiffusionKind::fourtakas, 1, 4, 0, false}};
  const int steps = 50;
  for (const Combo& k : combos) {
    test::TankGeometry g;
    RunConfig c = test::tank_config(g, k.eos, k.bc, k.ddt);
    c.cell_reach = k.reach;
    c.mdbc_corrector = k.mdbc_corrector;
    const ParticleSet init = test::stirred_tank(c, g, 7);
    auto cpu = make_cpu_solver(c, init);
    cuda::CudaOptions opt;
    opt.gather = k.gather;
    opt.packed = k.packed;
    auto gpu = cuda::make_cuda_solver(c, init, opt);
    double dt_rel = 0, pairs_rel = 0;
    for (int s = 0; s < steps; ++s) {
      const StepReport rc = cpu->step(1.0);
      const StepReport rg = gpu->step(1.0);
      ASSERT_FALSE(rc.failed) << rc.instability.describe();
      ASSERT_FALSE(rg.failed) << rg.instability.describe();
      dt_rel = std::max(dt_rel, std::fabs(rg.dt - rc.dt) / rc.dt);
      pairs_rel = std::max(pairs_rel, std::fabs(double(rg.pairs) - double(rc.pairs)) / rc.pairs);
    }
    EXPECT_EQ(gpu->step_count(), cpu->step_count());
    EXPECT_NEAR(gpu->time(), cpu->time(), 1e-5 * cpu->time());
    const FieldDiff d = compare(cpu->particles(), gpu->particles());
    std::printf("[cuda parity] eos %d bc %d ddt %d gather %d reach %d packed %d mdbc_corrector %d, %d steps, %zu particles: max |dx| "
                "%.3g m, |dv| %.3g m/s, |drho| fluid %.3g boundary %.3g kg/m^3, dt rel %.3g, pairs rel %.3g\n",
                int(k.eos), int(k.bc), int(k.ddt), k.gather, k.reach, k.packed, int(k.mdbc_corrector), steps, init.size(), d.pos, d.vel, d.rho_fluid,
                d.rho_boundary, dt_rel, pairs_rel);
    EXPECT_EQ(d.missing, 0u);
    EXPECT_LT(d.pos, 1e-6);
    EXPECT_LT(d.vel, 1e-4);
    EXPECT_LT(d.rho_fluid, 2e-4);
    EXPECT_LT(d.rho_boundary, 5e-4);
    EXPECT_LT(dt_rel, 1e-5);
    EXPECT_LT(pairs_rel, 1e-5);
    // pressure from the same EOS of the same densities
    std::vector<float> pc, pg;
    cpu->pressure(pc);
    gpu->pressure(pg);
    ASSERT_EQ(pc.size(), pg.size());
  }
}

// The driver's mode (batches of steps up to each output time, records read back once) gives
// exactly the states and steps of one step per call: the same graph runs either way.
// The packed neighbour records (CudaOptions::packed = 2) hold the same values as the SoA arrays
// and feed the same arithmetic in the same order: the runs are bit for bit the same, in both
// gather layouts, with mDBC (whose densities are written before the pack) and with DBC.
TEST(CudaLoop, PackedGatherIsBitIdentical) {
  SKIP_WITHOUT_DEVICE();
  struct Combo {
    EosKind eos;
    BoundaryKind bc;
    int gather, reach;
  };
  const Combo combos[] = {{EosKind::morris, BoundaryKind::mdbc, 1, 4},
                          {EosKind::morris, BoundaryKind::mdbc, 3, 1},
                          {EosKind::tait, BoundaryKind::dbc, 1, 2}};
  for (const Combo& k : combos) {
    test::TankGeometry g;
    RunConfig c = test::tank_config(g, k.eos, k.bc);
    c.cell_reach = k.reach;
    const ParticleSet init = test::stirred_tank(c, g, 5);
    cuda::CudaOptions soa, packed;
    soa.gather = packed.gather = k.gather;
    soa.packed = 1;
    packed.packed = 2;
    auto a = cuda::make_cuda_solver(c, init, soa);
    auto b = cuda::make_cuda_solver(c, init, packed);
    for (int s = 0; s < 40; ++s) {
      const StepReport ra = a->step(1.0);
      const StepReport rb = b->step(1.0);
      ASSERT_FALSE(ra.failed || rb.failed);
      ASSERT_EQ(ra.dt, rb.dt) << "step " << s;
      ASSERT_EQ(ra.pairs, rb.pairs) << "step " << s;
    }
    const FieldDiff d = compare(a->particles(), b->particles());
    std::printf("[cuda packed] eos %d bc %d gather %d reach %d: max |dx| %.3g |dv| %.3g |drho| %.3g %.3g\n",
                int(k.eos), int(k.bc), k.gather, k.reach, d.pos, d.vel, d.rho_fluid, d.rho_boundary);
    EXPECT_EQ(d.missing, 0u);
    EXPECT_EQ(d.pos + d.vel + d.rho_fluid + d.rho_boundary, 0.0);
  }
}

TEST(CudaLoop, LookaheadEqualsOneStepMode) {
  SKIP_WITHOUT_DEVICE();
  test::TankGeometry g;
  RunConfig c = test::tank_config(g, EosKind::morris, BoundaryKind::mdbc);
  c.t_end = 0.02;
  c.dt_out = 0.005;
  const ParticleSet init = test::stirred_tank(c, g, 3);
  cuda::CudaOptions look;
  look.lookahead = true;
  auto a = cuda::make_cuda_solver(c, init, look);
  auto b = cuda::make_cuda_solver(c, init);
  const double tol_out = 1e-9 * c.dt_out, t_stop = c.t_end * (1.0 - 1e-12);
  std::uint64_t next_k = 1;
  int outputs = 0;
  bool saw_pending = false;
  while (a->time() < t_stop) {
    const StepReport ra = a->step(c.t_end - a->time());
    const StepReport rb = b->step(c.t_end - b->time());
    ASSERT_FALSE(ra.failed || rb.failed);
    ASSERT_EQ(ra.dt, rb.dt);
    ASSERT_EQ(ra.pairs, rb.pairs);
    ASSERT_EQ(a->time(), b->time());
    const double t = a->time();
    if (t >= next_k * c.dt_out - tol_out) {  // the driver's output rule: the state is readable
      const FieldDiff d = compare(a->particles(), b->particles());
      EXPECT_EQ(d.pos + d.vel + d.rho_fluid + d.rho_boundary, 0.0) << "t = " << t;
      EXPECT_EQ(d.missing, 0u);
      ++outputs;
      next_k = static_cast<std::uint64_t>(std::floor((t + tol_out) / c.dt_out)) + 1;
    } else if (!saw_pending) {
      try {
        (void)a->particles();
      } catch (const std::logic_error&) {
        saw_pending = true;  // between outputs the device is ahead: reading is refused
      }
    }
  }
  EXPECT_EQ(outputs, 4);
  EXPECT_TRUE(saw_pending);
  EXPECT_EQ(a->step_count(), b->step_count());
  const FieldDiff d = compare(a->particles(), b->particles());
  EXPECT_EQ(d.pos + d.vel + d.rho_fluid + d.rho_boundary, 0.0);

  // max_steps: the batch never runs past it
  look.max_steps = 7;
  auto m = cuda::make_cuda_solver(c, init, look);
  while (m->step_count() < 7) m->step(c.t_end - m->time());
  EXPECT_EQ(m->step_count(), 7u);
  EXPECT_EQ(m->particles().size(), init.size());
}

// Instabilities name the same particle, fault and step as on the CPU.
TEST(CudaLoop, GuardsMatchCpu) {
  SKIP_WITHOUT_DEVICE();
  test::TankGeometry g;
  RunConfig c = test::tank_config(g);
  c.domain_xmin = -1;
  c.domain_xmax = 1;
  c.domain_zmin = -1;
  c.domain_zmax = 1;
  {  // NaN velocity
    ParticleSet ps;
    ps.push_back(11, kFluid, 0.0, 0.0, 0.f, 0.f, 0.f);
    ps.push_back(42, kFluid, 0.5, 0.5, std::numeric_limits<float>::quiet_NaN(), 0.f, 0.f);
    auto s = cuda::make_cuda_solver(c, ps);
    const StepReport r = s->step(1.0);
    ASSERT_TRUE(r.failed);
    EXPECT_EQ(r.instability.fault, Fault::not_finite);
    EXPECT_EQ(r.instability.id, 42u);
    EXPECT_EQ(r.instability.step, 1u);
  }
  {  // dt collapse: reported before the state is advanced
    RunConfig cg = c;
    cg.gravity = 1e12;
    ParticleSet ps;
    ps.push_back(5, kFluid, 0.0, 0.0, 0.f, 0.f, 0.f);
    ps.push_back(6, kFluid, 0.5, 0.0, 0.f, 0.f, 0.f);
    auto s = cuda::make_cuda_solver(cg, ps);
    auto cpu = make_cpu_solver(cg, ps);
    const StepReport r = s->step(1.0);
    const StepReport rc = cpu->step(1.0);
    ASSERT_TRUE(r.failed);
    EXPECT_EQ(r.instability.fault, Fault::dt_collapse);
    EXPECT_EQ(r.instability.id, rc.instability.id);
    EXPECT_LT(r.instability.dt, kDtCollapseFraction * cg.cfl * cg.h / cg.c0);
    EXPECT_EQ(s->step_count(), 0u);
    EXPECT_EQ(s->time(), 0.0);
    EXPECT_EQ(s->particles().z[0], 0.0);
  }
  {  // leaving the box: same step, particle and position as the CPU
    ParticleSet ps;
    ps.push_back(9, kFluid, 0.0, 0.99, 0.f, 20.f, 0.f);
    auto s = cuda::make_cuda_solver(c, ps);
    auto cpu = make_cpu_solver(c, ps);
    StepReport r, rc;
    for (int i = 0; i < 100 && !r.failed; ++i) r = s->step(1.0);
    for (int i = 0; i < 100 && !rc.failed; ++i) rc = cpu->step(1.0);
    ASSERT_TRUE(r.failed);
    EXPECT_EQ(r.instability.fault, Fault::left_domain);
    EXPECT_EQ(r.instability.id, 9u);
    EXPECT_EQ(r.instability.step, rc.instability.step);
    EXPECT_NEAR(r.instability.z, rc.instability.z, 1e-9);
    EXPECT_NEAR(r.instability.t, s->time(), 0.0);
    EXPECT_NE(r.instability.describe().find("particle id 9 (type 0)"), std::string::npos);
  }
}

namespace {

// run.conf of a tank case (every key of formats.md section 2; open boundaries and damping off).
void write_case(const fs::path& dir, const RunConfig& c, const ParticleSet& ps) {
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream f(dir / "run.conf");
  f << format_run_config(c);
  f.close();
  write_snapshot((dir / "particles.bin").string(), ps, nullptr,
                 {"x", "z", "vx", "vz", "rho", "gx", "gz"}, test::kRho0, 0.0, 0);
}

std::string snap(const fs::path& dir, int k) {
  char name[32];
  std::snprintf(name, sizeof name, "snap_%05d.bin", k);
  return (dir / "out" / name).string();
}

}  // namespace

// wcf-engine CASE_DIR --backend cuda: the snapshots of the CPU run, at the same steps.
TEST(CudaLoop, RunCaseWithCudaBackend) {
  SKIP_WITHOUT_DEVICE();
  test::TankGeometry g;
  g.length = 0.4;
  g.depth = 0.2;
  g.wall_top = 0.3;
  RunConfig c = test::tank_config(g);
  c.t_end = 0.05;
  c.dt_out = 0.02;
  c.threads = 2;
  const ParticleSet ps = test::still_water_tank(c, g);
  const fs::path dc = fs::temp_directory_path() / "wcf_cuda_case_cpu";
  const fs::path dg = fs::temp_directory_path() / "wcf_cuda_case_gpu";
  write_case(dc, c, ps);
  write_case(dg, c, ps);
  std::ostringstream ec, eg;
  RunOptions oc, og;
  og.backend = "cuda";
  ASSERT_EQ(run_case(dc.string(), oc, ec), kExitOk) << ec.str();
  ASSERT_EQ(run_case(dg.string(), og, eg), kExitOk) << eg.str();
  for (int k = 0; k < 3; ++k) {
    const Snapshot a = read_snapshot(snap(dc, k), test::kRho0), b = read_snapshot(snap(dg, k), test::kRho0);
    EXPECT_EQ(a.step, b.step) << k;
    EXPECT_NEAR(a.time, b.time, 1e-6 * a.time) << k;
    EXPECT_TRUE(b.has("p"));
    const FieldDiff d = compare(a.particles, b.particles);
    EXPECT_EQ(d.missing, 0u);
    EXPECT_LT(d.pos, 1e-6) << k;
    EXPECT_LT(d.vel, 1e-4) << k;
    EXPECT_LT(d.rho_fluid, 1e-2) << k;
  }
  EXPECT_FALSE(fs::exists(snap(dg, 3)));
  std::ifstream log(dg / "out" / "run.log");
  std::string first;
  std::getline(log, first);
  EXPECT_NE(first.find("backend cuda"), std::string::npos) << first;

  // instability: exit 3, the particle named, snapshots so far kept
  RunConfig cu = c;
  cu.dt_out = 0.002;
  cu.t_end = 0.2;
  ParticleSet pu = ps;
  pu.push_back(999999, kFluid, 0.2, 0.7, 0.f, 30.f, 0.f);
  const fs::path du = fs::temp_directory_path() / "wcf_cuda_case_unstable";
  write_case(du, cu, pu);
  std::ostringstream eu;
  ASSERT_EQ(run_case(du.string(), og, eu), kExitInstability) << eu.str();
  EXPECT_NE(eu.str().find("left the domain"), std::string::npos) << eu.str();
  EXPECT_NE(eu.str().find("particle id 999999 (type 0)"), std::string::npos) << eu.str();
  EXPECT_TRUE(fs::exists(snap(du, 0)));
  EXPECT_TRUE(fs::exists(snap(du, 1)));
}
