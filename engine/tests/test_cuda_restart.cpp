// Checkpoint / restart on the CUDA backend (issue 8; docs/engine.md "Restart"): a flume with
// open boundaries, waves on a current, Flather absorption at both ends and a damping zone, run
// by the driver (run_case, what wcf-engine's main calls) with --backend cuda, stopped with
// --max-steps between output times, restarted with --restart, and restarted again from an older
// checkpoint than the files after it: the snapshots are byte-identical to the uninterrupted GPU
// run and the log.csv rows equal (wall-time columns aside). A checkpoint whose low-pass dt is
// lost continues differently (the test can fail). Checkpoints cross backends (CPU -> GPU and
// GPU -> CPU) and continue to the end within round-off. At the API level: save() after a few
// one-step-mode steps, restore() into a fresh solver, both continue bit for bit; restore()
// refuses states that do not fit. Skipped without a CUDA device.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>

#include "app/simulation.h"
#include "backend/cuda/solver_cuda.h"
#include "core/solver.h"
#include "io/checkpoint.h"
#include "io/inlet_series.h"
#include "io/snapshot.h"
#include "test_util.h"

using namespace wcf;
namespace fs = std::filesystem;

namespace {

#define SKIP_WITHOUT_DEVICE() \
  if (!cuda::device_available()) GTEST_SKIP() << "no CUDA device"

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("wcf_cuda_restart_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

void spit(const fs::path& p, const std::string& s) {
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  f << s;
}

std::vector<std::string> lines_of(const fs::path& p) {
  std::ifstream f(p);
  std::vector<std::string> v;
  for (std::string l; std::getline(f, l);) v.push_back(l);
  return v;
}

void expect_same(const ParticleSet& a, const ParticleSet& b, const std::string& who) {
  ASSERT_EQ(a.size(), b.size()) << who;
  EXPECT_EQ(a.id, b.id) << who;
  EXPECT_EQ(a.type, b.type) << who;
  EXPECT_EQ(a.x, b.x) << who;
  EXPECT_EQ(a.z, b.z) << who;
  EXPECT_EQ(a.vx, b.vx) << who;
  EXPECT_EQ(a.vz, b.vz) << who;
  EXPECT_EQ(a.rho, b.rho) << who;
  EXPECT_EQ(a.gx, b.gx) << who;
  EXPECT_EQ(a.gz, b.gz) << who;
}

struct FlumeCase {
  RunConfig cfg;
  ParticleSet ps;
};

// The flume of test_restart.cpp (Restart.*): fluid [0, 1] x [0, 0.3] m at dp = 0.025 m carrying
// U = 0.1 m/s, bed of 5 layers under the buffers, a wave of 0.01 m amplitude and 1 s period at
// the inlet, a uniform current at the outlet, Flather absorption at both ends, damping of vz
// over [0.7, 1] m.
FlumeCase make_flume_case(const fs::path& dir, double t_end, double dt_out) {
  FlumeCase f;
  test::TankGeometry g;
  g.length = 1.0;
  g.depth = 0.3;
  g.dp = 0.025;
  RunConfig& c = f.cfg;
  c = test::tank_config(g);
  c.case_name = "cuda_restart_flume";
  const double dp = g.dp, d = g.depth, U = 0.1;
  const int nb = 8, nl = 5;
  const double w = nb * dp;
  c.domain_xmin = -w - 0.2;
  c.domain_xmax = g.length + w + 0.2;
  c.domain_zmin = -0.2;
  c.domain_zmax = d + 0.4;
  c.open_boundaries = true;
  c.inlet_x = 0.0;
  c.outlet_x = g.length;
  c.buffer_layers = nb;
  c.inlet_file = "inlet.dat";
  c.current_file = "current.dat";
  c.outlet_level = d;
  c.obc_det_min = 1e-3;
  c.damping = true;
  c.damping_x0 = 0.7;
  c.damping_x1 = 1.0;
  c.damping_beta = 50;
  c.damping_x = false;
  c.damping_z = true;
  c.inlet_absorption = true;
  c.outlet_absorption = true;
  c.absorption_strip = 0.1;
  c.absorption_tau = 0.05;
  c.t_end = t_end;
  c.dt_out = dt_out;
  c.threads = 1;
  c.output_fields = {"x", "z", "vx", "vz", "rho", "p"};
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
      f.ps.push_back(id++, kBoundary, (i + 0.5) * dp, z, 0.f, 0.f, test::hydrostatic_rho(c, z), 0.f,
                     float(-2.0 * z));
    }
  spit(dir / "run.conf", format_run_config(c));
  write_snapshot((dir / "particles.bin").string(), f.ps, nullptr,
                 {"x", "z", "vx", "vz", "rho", "gx", "gz"}, 0.0, 0);
  const double a = 0.01, om = 2 * M_PI / 1.0, T = 2.0;
  const int rows = 101;
  std::ostringstream in;
  in << "# format = wcf-inlet 1\n# still_water_level = " << d << "\n# n_sections = 1\n"
     << "# x_sections = " << -0.5 * w << "\n# n_heights = 1\n# heights = " << 0.5 * d
     << "\n# n_rows = " << rows << "\n# t_end = " << T << "\n# columns = t zs_0 u_0_0\n"
     << "# units = s m m/s\n";
  char buf[128];
  for (int r = 0; r < rows; ++r) {
    const double t = T * r / (rows - 1);
    std::snprintf(buf, sizeof buf, "%.9e %.9e %.9e\n", t, d + a * std::sin(om * t),
                  U + a * std::sqrt(c.gravity / d) * std::sin(om * t));
    in << buf;
  }
  spit(dir / "inlet.dat", in.str());
  std::ostringstream cur;
  cur << "# format = wcf-current 1\n# still_water_level = " << d
      << "\n# kind = uniform\n# n_points = 2\n# columns = z u\n# units = m m/s\n0 " << U << "\n"
      << d << " " << U << "\n";
  spit(dir / "current.dat", cur.str());
  return f;
}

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

std::vector<fs::path> snapshots_of(const fs::path& dir) {
  std::vector<fs::path> v;
  for (const auto& e : fs::directory_iterator(dir / "out"))
    if (e.path().filename().string().rfind("snap_", 0) == 0) v.push_back(e.path());
  std::sort(v.begin(), v.end());
  return v;
}

// log.csv rows without the wall-time columns (wall_s, steps_per_s, interactions_per_s).
std::vector<std::string> csv_rows_without_wall(const fs::path& p) {
  std::vector<std::string> out;
  for (const auto& l : lines_of(p)) {
    std::vector<std::string> cols;
    std::stringstream ss(l);
    for (std::string c; std::getline(ss, c, ',');) cols.push_back(c);
    std::string r;
    for (std::size_t i = 0; i < cols.size(); ++i)
      if (i < 7 || i > 9) r += cols[i] + ",";
    out.push_back(r);
  }
  return out;
}

std::string step_of(const std::string& row) {
  const auto a = row.find(','), b = row.find(',', a + 1);
  return row.substr(a + 1, b - a - 1);
}

constexpr double kTEnd = 0.3, kDtOut = 0.05;

}  // namespace

// Stop at step 150 (between outputs), restart to 420, restart again from the step-150
// checkpoint to the end: all 7 snapshots byte-identical to the uninterrupted GPU run, log.csv
// rows equal, the final checkpoints' states equal field by field.
TEST(CudaRestart, FlumeWithOpenBoundariesIsBitIdentical) {
  SKIP_WITHOUT_DEVICE();
  const fs::path a = fresh_dir("a"), b = fresh_dir("b");
  make_flume_case(a, kTEnd, kDtOut);
  make_flume_case(b, kTEnd, kDtOut);
  std::ostringstream ea, eb1, eb2, eb3;
  ASSERT_EQ(run_case(a.string(), opts("cuda"), ea), kExitOk) << ea.str();
  ASSERT_TRUE(fs::exists(a / "out" / "checkpoint.bin")) << "a cuda run writes checkpoints";
  ASSERT_EQ(run_case(b.string(), opts("cuda", 150), eb1), kExitOk) << eb1.str();
  const std::string ck150 = slurp(b / "out" / "checkpoint.bin");
  ASSERT_EQ(read_checkpoint((b / "out" / "checkpoint.bin").string()).solver.step, 150u);
  ASSERT_EQ(run_case(b.string(), opts("cuda", 420, true), eb2), kExitOk) << eb2.str();
  ASSERT_GE(snapshots_of(b).size(), 5u);  // got past a few outputs after the first restart
  spit(b / "out" / "checkpoint.bin", ck150);
  ASSERT_EQ(run_case(b.string(), opts("cuda", -1, true), eb3), kExitOk) << eb3.str();

  const auto csv_a = csv_rows_without_wall(a / "out" / "log.csv");
  ASSERT_GE(csv_a.size(), 8u);
  const auto sa = snapshots_of(a), sb = snapshots_of(b);
  ASSERT_EQ(sa.size(), 7u);  // t = 0, 0.05, ..., 0.3
  ASSERT_EQ(sb.size(), sa.size());
  for (std::size_t k = 0; k < sa.size(); ++k) {
    EXPECT_EQ(sa[k].filename(), sb[k].filename());
    EXPECT_TRUE(slurp(sa[k]) == slurp(sb[k])) << sb[k] << " differs from the uninterrupted run";
  }
  // the run exercised the open boundaries, the reservoir and the absorption
  const Checkpoint cka = read_checkpoint((a / "out" / "checkpoint.bin").string());
  const Checkpoint ckb = read_checkpoint((b / "out" / "checkpoint.bin").string());
  EXPECT_EQ(cka.backend, "cuda");
  EXPECT_GT(cka.solver.created, 0u);
  EXPECT_GT(cka.solver.removed + cka.solver.counters.mass_out[1], 0.0);
  EXPECT_GT(cka.solver.inactive.size(), 0u);
  EXPECT_NE(cka.solver.counters.eta_filtered[0], 0.0);
  EXPECT_GT(read_snapshot(sa.back().string()).particles.count_by_type()[kInlet], 0u);
  expect_same(cka.solver.active, ckb.solver.active, "active");
  expect_same(cka.solver.inactive, ckb.solver.inactive, "reservoir");
  EXPECT_EQ(cka.solver.t, ckb.solver.t);
  EXPECT_EQ(cka.solver.step, ckb.solver.step);
  EXPECT_EQ(cka.solver.created, ckb.solver.created);
  EXPECT_EQ(cka.solver.removed, ckb.solver.removed);
  EXPECT_EQ(cka.solver.next_id, ckb.solver.next_id);
  EXPECT_EQ(cka.solver.last_dt, ckb.solver.last_dt);
  for (int k = 0; k < 2; ++k) {
    EXPECT_EQ(cka.solver.counters.mass_in[k], ckb.solver.counters.mass_in[k]);
    EXPECT_EQ(cka.solver.counters.mass_out[k], ckb.solver.counters.mass_out[k]);
    EXPECT_EQ(cka.solver.counters.eta_raw[k], ckb.solver.counters.eta_raw[k]);
    EXPECT_EQ(cka.solver.counters.eta_filtered[k], ckb.solver.counters.eta_filtered[k]);
    EXPECT_EQ(cka.solver.counters.du[k], ckb.solver.counters.du[k]);
  }
  EXPECT_EQ(cka.driver.interactions, ckb.driver.interactions);
  EXPECT_EQ(ckb.driver.restarts, 1u);  // the second restart continued the step-150 checkpoint

  // log.csv: the rows of A plus the row B1 wrote when it stopped at step 150; no step twice
  const auto csv_b = csv_rows_without_wall(b / "out" / "log.csv");
  std::set<std::string> steps;
  for (const auto& r : csv_b) EXPECT_TRUE(steps.insert(step_of(r)).second) << "row twice: " << r;
  std::vector<std::string> without_150;
  for (const auto& r : csv_b)
    if (step_of(r) != "150") without_150.push_back(r);
  EXPECT_EQ(without_150, csv_a);
  EXPECT_EQ(steps.count("150"), 1u);
  EXPECT_EQ(steps.count("420"), 0u);
  const std::string log = slurp(b / "out" / "run.log");
  EXPECT_NE(log.find("restart 1 of case 'cuda_restart_flume'"), std::string::npos);
  EXPECT_NE(log.find("bit-identical to an uninterrupted run on the same GPU model"), std::string::npos);
  EXPECT_EQ(log.find("does not support restart"), std::string::npos);
  EXPECT_NE(log.find("finished"), std::string::npos);
}

// The test above can fail: the same restart from a checkpoint whose low-pass dt is lost
// (last_dt = 0, so the first low-pass update after the restart does not advance the filter) continues
// differently.
TEST(CudaRestart, LosingTheLowPassDtChangesTheContinuation) {
  SKIP_WITHOUT_DEVICE();
  const fs::path a = fresh_dir("mut_a"), b = fresh_dir("mut_b");
  make_flume_case(a, 0.1, kDtOut);
  make_flume_case(b, 0.1, kDtOut);
  std::ostringstream ea, eb1, eb2;
  ASSERT_EQ(run_case(a.string(), opts("cuda"), ea), kExitOk) << ea.str();
  ASSERT_EQ(run_case(b.string(), opts("cuda", 60), eb1), kExitOk) << eb1.str();
  const std::string ck = (b / "out" / "checkpoint.bin").string();
  Checkpoint c = read_checkpoint(ck);
  ASSERT_EQ(c.solver.step, 60u);
  ASSERT_GT(c.solver.last_dt, 0.0);
  c.solver.last_dt = 0.0;
  write_checkpoint(ck, c, false);
  ASSERT_EQ(run_case(b.string(), opts("cuda", -1, true), eb2), kExitOk) << eb2.str();
  const auto sa = snapshots_of(a), sb = snapshots_of(b);
  ASSERT_EQ(sa.size(), 3u);  // t = 0, 0.05, 0.1
  ASSERT_EQ(sb.size(), sa.size());
  ASSERT_LT(c.solver.t, 0.1 - 1e-3);  // the checkpoint is before the last output
  for (std::size_t k = 0; k + 1 < sa.size(); ++k)
    if (read_snapshot(sb[k].string()).time < c.solver.t)  // written before the checkpoint
      EXPECT_TRUE(slurp(sa[k]) == slurp(sb[k])) << sb[k];
  EXPECT_FALSE(slurp(sa.back()) == slurp(sb.back())) << "the lost low-pass dt changed nothing";
}

// A checkpoint of one backend continues on the other (the formats are the same): CPU -> GPU and
// GPU -> CPU, stopped at step 150, to the end; run.log says it is equal within round-off only.
// Compared with the uninterrupted GPU run: the same number of snapshots, particle counts by type
// within 2 % and the fluid centre of mass within 3 mm in x, 1 mm in z (a short run: the backends differ by
// round-off, docs/performance.md).
TEST(CudaRestart, CheckpointsCrossBackends) {
  SKIP_WITHOUT_DEVICE();
  const fs::path ref = fresh_dir("x_ref");
  make_flume_case(ref, kTEnd, kDtOut);
  std::ostringstream er;
  ASSERT_EQ(run_case(ref.string(), opts("cuda"), er), kExitOk) << er.str();
  const Snapshot fin_ref = read_snapshot(snapshots_of(ref).back().string());
  auto centre = [](const ParticleSet& p, double& xc, double& zc) {
    xc = zc = 0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.type[i] == kFluid) {
        xc += p.x[i];
        zc += p.z[i];
        ++n;
      }
    xc /= std::max<std::size_t>(n, 1);
    zc /= std::max<std::size_t>(n, 1);
  };
  for (const auto& [first, second] : {std::pair<std::string, std::string>{"cpu", "cuda"},
                                      std::pair<std::string, std::string>{"cuda", "cpu"}}) {
    const std::string who = first + " -> " + second;
    const fs::path d = fresh_dir("x_" + first);
    const double m_fluid = make_flume_case(d, kTEnd, kDtOut).cfg.mass_fluid;
    std::ostringstream e1, e2;
    ASSERT_EQ(run_case(d.string(), opts(first, 150), e1), kExitOk) << who << e1.str();
    EXPECT_EQ(read_checkpoint((d / "out" / "checkpoint.bin").string()).backend, first);
    ASSERT_EQ(run_case(d.string(), opts(second, -1, true), e2), kExitOk) << who << e2.str();
    const std::string log = slurp(d / "out" / "run.log");
    EXPECT_NE(log.find("backend " + second + ", 1 threads (the checkpoint: " + first),
              std::string::npos) << who;
    EXPECT_NE(log.find("equal within round-off only"), std::string::npos) << who;
    EXPECT_NE(log.find("finished"), std::string::npos) << who;
    const auto s = snapshots_of(d);
    ASSERT_EQ(s.size(), 7u) << who;
    const Snapshot fin = read_snapshot(s.back().string());
    EXPECT_NEAR(fin.time, kTEnd, 1e-9) << who;
    const auto c = fin.particles.count_by_type(), cr = fin_ref.particles.count_by_type();
    for (int k = 0; k < kNumTypes; ++k)
      EXPECT_NEAR(double(c[k]), double(cr[k]), 0.02 * cr[k] + 2) << who << " type " << k;
    double x, z, xr, zr;
    centre(fin.particles, x, z);
    centre(fin_ref.particles, xr, zr);
    EXPECT_NEAR(x, xr, 3e-3) << who;
    EXPECT_NEAR(z, zr, 1e-3) << who;
    // the restored mass counters continued (whole particle masses, not reset)
    const Checkpoint ck = read_checkpoint((d / "out" / "checkpoint.bin").string());
    const Checkpoint ckr = read_checkpoint((ref / "out" / "checkpoint.bin").string());
    for (int k = 0; k < 2; ++k)
      EXPECT_NEAR(ck.solver.counters.mass_in[k], ckr.solver.counters.mass_in[k],
                  0.05 * ckr.solver.counters.mass_in[k] + 3 * m_fluid)
          << who << " zone " << k;
  }
}

// API level, one-step mode: 40 steps, save; a fresh solver restores it; both run 40 more steps:
// the same particles, reservoir and counters bit for bit; save() right after restore() gives
// back the saved state. restore() refuses a state with more particles than the device slots,
// a mass counter that is not a whole number of particle masses, and a reservoir particle of a
// non-buffer type, naming what is wrong.
TEST(CudaRestart, SaveRestoreContinuesBitForBitAndRefusesMisfits) {
  SKIP_WITHOUT_DEVICE();
  const fs::path dir = fresh_dir("api");
  FlumeCase f = make_flume_case(dir, kTEnd, kDtOut);
  const OpenBoundaryInputs obc = read_open_boundary_inputs(f.cfg, dir.string());
  auto s1 = cuda::make_cuda_solver(f.cfg, f.ps, cuda::CudaOptions{}, obc);
  ASSERT_TRUE(s1->supports_restart());
  for (int i = 0; i < 40; ++i) ASSERT_FALSE(s1->step(1.0).failed);
  SolverState st;
  s1->save(st);
  EXPECT_EQ(st.step, 40u);
  EXPECT_EQ(st.active.size(), s1->particles().size());
  EXPECT_GT(st.inactive.size(), 0u);
  EXPECT_EQ(st.counters.n_inactive, st.inactive.size());

  auto s2 = cuda::make_cuda_solver(f.cfg, f.ps, cuda::CudaOptions{}, obc);
  s2->restore(st);
  SolverState back;
  s2->save(back);
  expect_same(back.active, st.active, "save after restore: active");
  expect_same(back.inactive, st.inactive, "save after restore: reservoir");
  EXPECT_EQ(back.t, st.t);
  EXPECT_EQ(back.next_id, st.next_id);
  EXPECT_EQ(back.last_dt, st.last_dt);
  for (int k = 0; k < 2; ++k) {
    EXPECT_EQ(back.counters.mass_in[k], st.counters.mass_in[k]);
    EXPECT_EQ(back.counters.eta_filtered[k], st.counters.eta_filtered[k]);
    EXPECT_EQ(back.absorb_h0[k], st.absorb_h0[k]);
  }
  for (int i = 0; i < 40; ++i) {
    const StepReport r1 = s1->step(1.0), r2 = s2->step(1.0);
    ASSERT_FALSE(r1.failed || r2.failed);
    ASSERT_EQ(r1.dt, r2.dt) << "step " << i;
    ASSERT_EQ(r1.pairs, r2.pairs) << "step " << i;
  }
  SolverState e1, e2;
  s1->save(e1);
  s2->save(e2);
  expect_same(e1.active, e2.active, "continued: active");
  expect_same(e1.inactive, e2.inactive, "continued: reservoir");
  EXPECT_EQ(e1.created, e2.created);
  EXPECT_EQ(e1.removed, e2.removed);
  for (int k = 0; k < 2; ++k) EXPECT_EQ(e1.counters.du[k], e2.counters.du[k]);

  auto expect_refused = [&](SolverState bad, const std::string& needle) {
    auto s = cuda::make_cuda_solver(f.cfg, f.ps, cuda::CudaOptions{}, obc);
    try {
      s->restore(bad);
      ADD_FAILURE() << "accepted: " << needle;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  {
    SolverState bad = st;  // far more particles than the capacity
    for (int r = 0; r < 4; ++r)
      for (std::size_t i = 0, n = bad.inactive.size(); i < n; ++i) bad.inactive.append_from(st.inactive, i);
    for (int r = 0; r < 10; ++r)  // (capacity: initial slots + max(25 %, 4096))
      for (std::size_t i = 0; i < st.active.size(); ++i) bad.active.append_from(st.active, i);
    expect_refused(bad, "slots of the CUDA backend");
  }
  {
    SolverState bad = st;
    bad.counters.mass_in[0] += 0.5 * f.cfg.mass_fluid;
    expect_refused(bad, "not a whole number of fluid particle masses");
  }
  {
    SolverState bad = st;
    bad.inactive.type[0] = kFluid;
    expect_refused(bad, "(expected 2 or 3)");
  }
}
