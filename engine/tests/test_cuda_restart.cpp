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
#include "restart_fixture.h"
#include "test_util.h"

using namespace wcf;
using namespace wcf::test;
namespace fs = std::filesystem;

namespace {

#define SKIP_WITHOUT_DEVICE() \
  if (!cuda::device_available()) GTEST_SKIP() << "no CUDA device"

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

constexpr double kTEnd = 0.3, kDtOut = 0.05;

}  // namespace

// Stop at step 150 (between outputs), restart to 420, restart again from the step-150
// checkpoint to the end: all 7 snapshots byte-identical to the uninterrupted GPU run, log.csv
// rows equal, the final checkpoints' states equal field by field.
TEST(CudaRestart, FlumeWithOpenBoundariesIsBitIdentical) {
  SKIP_WITHOUT_DEVICE();
  const fs::path a = fresh_dir("wcf_cuda_restart_a"), b = fresh_dir("wcf_cuda_restart_b");
  make_flume_case(a, kTEnd, kDtOut, "cuda_restart_flume");
  make_flume_case(b, kTEnd, kDtOut, "cuda_restart_flume");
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
  EXPECT_GT(read_snapshot(sa.back().string(), test::kRho0).particles.count_by_type()[kInlet], 0u);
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
  const fs::path a = fresh_dir("wcf_cuda_restart_mut_a"), b = fresh_dir("wcf_cuda_restart_mut_b");
  make_flume_case(a, 0.1, kDtOut, "cuda_restart_flume");
  make_flume_case(b, 0.1, kDtOut, "cuda_restart_flume");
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
    if (read_snapshot(sb[k].string(), test::kRho0).time < c.solver.t)  // written before the checkpoint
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
  const fs::path ref = fresh_dir("wcf_cuda_restart_x_ref");
  make_flume_case(ref, kTEnd, kDtOut, "cuda_restart_flume");
  std::ostringstream er;
  ASSERT_EQ(run_case(ref.string(), opts("cuda"), er), kExitOk) << er.str();
  const Snapshot fin_ref = read_snapshot(snapshots_of(ref).back().string(), test::kRho0);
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
    const fs::path d = fresh_dir("wcf_cuda_restart_x_" + first);
    const double m_fluid = make_flume_case(d, kTEnd, kDtOut, "cuda_restart_flume").cfg.mass_fluid;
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
    const Snapshot fin = read_snapshot(s.back().string(), test::kRho0);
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
  const fs::path dir = fresh_dir("wcf_cuda_restart_api");
  FlumeCase f = make_flume_case(dir, kTEnd, kDtOut, "cuda_restart_flume");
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
      for (std::size_t i = 0, n = st.inactive.size(); i < n; ++i) bad.inactive.append_from(st.inactive, i);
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
