// Checkpoint / restart (io/checkpoint.h, --restart) and output failures (io/atomic_file.h):
// the checkpoint file round-trips and rejects corruption; a flume with open boundaries, waves on
// a current, absorbing inlet and outlet and a damping zone, stopped and restarted twice (once
// from a checkpoint older than the files after it), writes the same snapshots bit for bit as an
// uninterrupted run on the CPU with the same thread count; a full file-size limit and an out/
// that is a file stop the run with exit status 4 and a message naming the path.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>

#include "app/simulation.h"
#include "io/checkpoint.h"
#include "io/snapshot.h"
#include "restart_fixture.h"
#include "test_util.h"

using namespace wcf;
using namespace wcf::test;
namespace fs = std::filesystem;

namespace {

ParticleSet random_set(std::size_t n, unsigned seed, bool buffers_only) {
  ParticleSet ps;
  unsigned s = seed;
  auto rnd = [&] {
    s = s * 1664525u + 1013904223u;
    return (s >> 8) / double(1u << 24);
  };
  for (std::size_t i = 0; i < n; ++i)
    ps.push_back(static_cast<std::uint32_t>(1000 + 7 * i + seed),
                 static_cast<std::uint8_t>(buffers_only ? 2 + i % 2 : i % 4), rnd() * 3 - 1,
                 rnd() * 0.7, float(rnd() - 0.5), float(rnd() - 0.5), float(990 + 20 * rnd()),
                 float(rnd() * 0.01), float(rnd() * 0.02));
  return ps;
}

RunOptions quiet(long long max_steps = -1, bool restart = false) {
  RunOptions o;
  o.threads = 1;
  o.max_steps = max_steps;
  o.restart = restart;
  o.progress_s = 0;
  return o;
}

// Run the engine executable in a child with a file size limit (SIGXFSZ ignored, as the engine
// also does): returns the exit status, stderr in `err`.
int run_with_file_size_limit(const fs::path& dir, rlim_t bytes, std::string& err) {
  const fs::path err_file = dir / "stderr.txt";
  const pid_t pid = fork();
  if (pid == 0) {
    struct rlimit rl{bytes, bytes};
    setrlimit(RLIMIT_FSIZE, &rl);
    signal(SIGXFSZ, SIG_IGN);
    if (!freopen(err_file.c_str(), "w", stderr)) _exit(99);
    execl(WCF_ENGINE_EXE, WCF_ENGINE_EXE, dir.c_str(), "--threads", "1", "--progress", "0",
          static_cast<char*>(nullptr));
    _exit(98);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  err = slurp(err_file);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace

TEST(Checkpoint, RoundTripAndCorruption) {
  const fs::path dir = fresh_dir("wcf_restart_ckpt");
  const std::string path = (dir / "checkpoint.bin").string();
  Checkpoint ck;
  ck.case_hash = 0x0123456789abcdefull;
  ck.backend = "cpu";
  ck.threads = 3;
  SolverState& s = ck.solver;
  s.active = random_set(37, 1, false);
  s.inactive = random_set(5, 2, true);
  s.t = 1.2345678901234567;
  s.step = 4242;
  s.created = 17;
  s.removed = 9;
  s.next_id = 99999;
  for (int k = 0; k < 2; ++k) {
    s.counters.mass_in[k] = 1.5 + k;
    s.counters.mass_out[k] = 2.25 + k;
    s.counters.eta_raw[k] = -0.001 * (k + 1);
    s.counters.eta_filtered[k] = 0.0007 * (k + 1);
    s.counters.du[k] = 0.003 / 7.0 * (k + 1);
    s.absorb_h0[k] = 0.3 + 1e-9 * k;
  }
  s.last_dt = 6.1e-4;
  ck.driver.next_output = 13;
  ck.driver.n_snapshots = 12;
  ck.driver.interactions = 123456789012ull;
  ck.driver.last_row_step = 4240;
  ck.driver.last_dt = 6.2e-4;
  ck.driver.wall_s = 12.5;
  ck.driver.logs = {4321, 1234};
  ck.driver.restarts = 2;
  write_checkpoint(path, ck);
  EXPECT_FALSE(fs::exists(path + ".tmp"));

  const Checkpoint r = read_checkpoint(path);
  EXPECT_EQ(r.case_hash, ck.case_hash);
  EXPECT_EQ(r.backend, "cpu");
  EXPECT_EQ(r.threads, 3);
  expect_same(r.solver.active, s.active);
  expect_same(r.solver.inactive, s.inactive);
  EXPECT_EQ(r.solver.t, s.t);
  EXPECT_EQ(r.solver.step, s.step);
  EXPECT_EQ(r.solver.created, s.created);
  EXPECT_EQ(r.solver.removed, s.removed);
  EXPECT_EQ(r.solver.next_id, s.next_id);
  EXPECT_EQ(r.solver.last_dt, s.last_dt);
  EXPECT_EQ(r.solver.counters.n_inactive, 5u);
  for (int k = 0; k < 2; ++k) {
    EXPECT_EQ(r.solver.counters.mass_in[k], s.counters.mass_in[k]);
    EXPECT_EQ(r.solver.counters.mass_out[k], s.counters.mass_out[k]);
    EXPECT_EQ(r.solver.counters.eta_raw[k], s.counters.eta_raw[k]);
    EXPECT_EQ(r.solver.counters.eta_filtered[k], s.counters.eta_filtered[k]);
    EXPECT_EQ(r.solver.counters.du[k], s.counters.du[k]);
    EXPECT_EQ(r.solver.absorb_h0[k], s.absorb_h0[k]);
  }
  EXPECT_EQ(r.driver.next_output, 13u);
  EXPECT_EQ(r.driver.n_snapshots, 12u);
  EXPECT_EQ(r.driver.interactions, 123456789012ull);
  EXPECT_EQ(r.driver.last_row_step, 4240u);
  EXPECT_EQ(r.driver.last_dt, 6.2e-4);
  EXPECT_EQ(r.driver.wall_s, 12.5);
  EXPECT_EQ(r.driver.logs.run_log, 4321u);
  EXPECT_EQ(r.driver.logs.log_csv, 1234u);
  EXPECT_EQ(r.driver.restarts, 2u);

  const std::string good = slurp(path);
  auto error_of = [&](const std::string& bytes) -> std::string {
    spit(path, bytes);
    try {
      read_checkpoint(path);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  std::string bad = good;
  bad[400] ^= 0x10;  // one bit of the particle data
  EXPECT_NE(error_of(bad).find("checksum"), std::string::npos) << error_of(bad);
  EXPECT_NE(error_of(good.substr(0, good.size() - 16)).find("truncated"), std::string::npos);
  bad = good;
  bad[2] = 'X';
  EXPECT_NE(error_of(bad).find("magic"), std::string::npos);
  bad = good;
  bad[8] = 7;
  EXPECT_NE(error_of(bad).find("version 7"), std::string::npos) << error_of(bad);
  EXPECT_EQ(error_of(good), "");
  fs::remove(path);
  try {
    read_checkpoint(path);
    ADD_FAILURE() << "an absent checkpoint was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

// Uninterrupted run A; run B stopped at step 150 (between outputs), restarted and stopped at
// step 420, then restarted from the step-150 checkpoint again (as after a kill that left
// snapshots and log rows newer than its checkpoint) up to t_end.
TEST(Restart, FlumeWithOpenBoundariesIsBitIdentical) {
  const fs::path a = fresh_dir("wcf_restart_flume_a"), b = fresh_dir("wcf_restart_flume_b");
  make_flume_case(a, 0.3, 0.05);
  make_flume_case(b, 0.3, 0.05);
  std::ostringstream ea, eb1, eb2, eb3;
  ASSERT_EQ(run_case(a.string(), quiet(), ea), kExitOk) << ea.str();
  ASSERT_EQ(run_case(b.string(), quiet(150), eb1), kExitOk) << eb1.str();
  const std::string ck150 = slurp(b / "out" / "checkpoint.bin");
  ASSERT_EQ(run_case(b.string(), quiet(420, true), eb2), kExitOk) << eb2.str();
  ASSERT_GE(snapshots_of(b).size(), 5u);  // got past a few outputs after the first restart
  spit(b / "out" / "checkpoint.bin", ck150);
  ASSERT_EQ(run_case(b.string(), quiet(-1, true), eb3), kExitOk) << eb3.str();

  // the run did exercise the open boundaries
  const auto csv_a = csv_rows_without_wall(a / "out" / "log.csv");
  ASSERT_GE(csv_a.size(), 8u);
  const std::string last = lines_of(a / "out" / "log.csv").back();
  EXPECT_EQ(last.rfind("0.3,", 0), 0u) << last;

  const auto sa = snapshots_of(a), sb = snapshots_of(b);
  ASSERT_EQ(sa.size(), 7u);  // t = 0, 0.05, ..., 0.3
  ASSERT_EQ(sb.size(), sa.size());
  for (std::size_t k = 0; k < sa.size(); ++k) {
    EXPECT_EQ(sa[k].filename(), sb[k].filename());
    EXPECT_TRUE(slurp(sa[k]) == slurp(sb[k])) << sb[k] << " differs from the uninterrupted run";
  }
  const Snapshot fin = read_snapshot(sa.back().string(), test::kRho0);
  EXPECT_GT(fin.particles.count_by_type()[kInlet], 0u);
  const Checkpoint cka = read_checkpoint((a / "out" / "checkpoint.bin").string());
  const Checkpoint ckb = read_checkpoint((b / "out" / "checkpoint.bin").string());
  EXPECT_GT(cka.solver.created, 0u);
  EXPECT_GT(cka.solver.removed + cka.solver.counters.mass_out[1], 0.0);
  EXPECT_GT(cka.solver.inactive.size(), 0u);
  EXPECT_NE(cka.solver.counters.eta_filtered[0], 0.0);
  expect_same(cka.solver.active, ckb.solver.active);
  expect_same(cka.solver.inactive, ckb.solver.inactive);
  EXPECT_EQ(cka.solver.counters.eta_filtered[1], ckb.solver.counters.eta_filtered[1]);
  EXPECT_EQ(ckb.driver.restarts, 1u);  // the second restart continued the step-150 checkpoint

  // log.csv: the rows of A, in order, plus the row B1 wrote when it stopped at step 150; the
  // rows B2 wrote after step 150 were dropped by the second restart: no step twice
  const auto csv_b = csv_rows_without_wall(b / "out" / "log.csv");
  std::vector<std::string> expected = csv_a;
  std::set<std::string> steps;
  for (const auto& r : csv_b) EXPECT_TRUE(steps.insert(step_of(r)).second) << "row twice: " << r;
  std::vector<std::string> without_150;
  for (const auto& r : csv_b)
    if (step_of(r) != "150") without_150.push_back(r);
  EXPECT_EQ(without_150, expected);
  EXPECT_EQ(steps.count("150"), 1u);
  EXPECT_EQ(steps.count("420"), 0u);
  const std::string log = slurp(b / "out" / "run.log");
  EXPECT_NE(log.find("restart 1 of case 'restart_flume'"), std::string::npos);
  EXPECT_NE(log.find("finished"), std::string::npos);
  EXPECT_EQ(log.find("step 420 "), std::string::npos) << "rows after the checkpoint were kept";
}

// The backend-independent checks of a state to restore (core/solver.h check_restorable, called by
// both backends' restore()): each defect is refused with a message that names it.
TEST(Restart, CheckRestorableNamesEachDefect) {
  SolverState good;
  good.active = random_set(40, 3, false);
  good.inactive = random_set(8, 5, true);
  good.t = 1.5;
  std::uint64_t max_id = 0;
  for (std::size_t i = 0; i < good.active.size(); ++i) max_id = std::max<std::uint64_t>(max_id, good.active.id[i]);
  for (std::size_t i = 0; i < good.inactive.size(); ++i) max_id = std::max<std::uint64_t>(max_id, good.inactive.id[i]);
  good.next_id = max_id + 1;
  EXPECT_NO_THROW(check_restorable(good, true));
  auto refused = [](const SolverState& s, bool obc) -> std::string {
    try {
      check_restorable(s, obc);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  auto expect_refused = [&](const SolverState& s, bool obc, const std::string& phrase) {
    const std::string msg = refused(s, obc);
    EXPECT_NE(msg.find("restart state: "), std::string::npos) << "'" << msg << "'";
    EXPECT_NE(msg.find(phrase), std::string::npos) << "'" << msg << "' lacks '" << phrase << "'";
  };
  SolverState s = good;
  s.t = std::nan("");
  expect_refused(s, true, "is not finite and >= 0");
  s = good;
  s.t = -1;
  expect_refused(s, true, "is not finite and >= 0");
  s = good;
  s.active = ParticleSet{};
  expect_refused(s, true, "no particles");
  expect_refused(good, false, "8 inactive buffer particles, but this case has open_boundaries = off");
  s = good;
  s.active.type[7] = 9;
  expect_refused(s, true, "particle 7 has type 9");
  s = good;
  s.inactive.type[2] = kFluid;
  expect_refused(s, true, "inactive particle 2 has type 0 (expected 2 or 3)");
  s = good;
  s.next_id = max_id;
  expect_refused(s, true, "next id " + std::to_string(max_id) + " is not above the largest id");
  s.inactive = ParticleSet{};  // without open boundaries next_id is not used
  EXPECT_EQ(refused(s, false), "");
}

TEST(Restart, RefusesMissingCorruptOrForeignCheckpoint) {
  const fs::path dir = fresh_dir("wcf_restart_refuse");
  make_flume_case(dir, 0.02, 0.01);
  std::ostringstream e1;
  EXPECT_EQ(run_case(dir.string(), quiet(-1, true), e1), kExitBadInput);
  EXPECT_NE(e1.str().find("checkpoint.bin: cannot open"), std::string::npos) << e1.str();
  std::ostringstream e2;
  ASSERT_EQ(run_case(dir.string(), quiet(5), e2), kExitOk) << e2.str();
  const fs::path ck = dir / "out" / "checkpoint.bin";
  const std::string good = slurp(ck);
  std::string bad = good;
  bad[bad.size() / 2] ^= 1;
  spit(ck, bad);
  std::ostringstream e3;
  EXPECT_EQ(run_case(dir.string(), quiet(-1, true), e3), kExitBadInput);
  EXPECT_NE(e3.str().find("checksum"), std::string::npos) << e3.str();
  spit(ck, good);
  {  // a different case: run.conf edited (a comment is enough)
    std::ofstream f(dir / "run.conf", std::ios::app);
    f << "# edited\n";
  }
  std::ostringstream e4;
  EXPECT_EQ(run_case(dir.string(), quiet(-1, true), e4), kExitBadInput);
  EXPECT_NE(e4.str().find("different case"), std::string::npos) << e4.str();
  // log.csv shorter than the checkpoint counted
  spit(dir / "run.conf", slurp(dir / "run.conf").substr(0, slurp(dir / "run.conf").size() - 9));
  spit(dir / "out" / "log.csv", "time\n");
  std::ostringstream e5;
  EXPECT_EQ(run_case(dir.string(), quiet(-1, true), e5), kExitBadInput);
  EXPECT_NE(e5.str().find("log.csv: has 5 bytes"), std::string::npos) << e5.str();
}

TEST(OutputFailure, FileSizeLimitStopsWithPathAndKeepsEarlierFiles) {
  const fs::path dir = fresh_dir("wcf_restart_fsize");
  make_flume_case(dir, 0.05, 0.01);
  std::string err;
  ASSERT_EQ(run_with_file_size_limit(dir, 1 << 30, err), kExitOk) << err;
  const auto snap_bytes = fs::file_size(dir / "out" / "snap_00000.bin");
  const auto ck_bytes = fs::file_size(dir / "out" / "checkpoint.bin");
  ASSERT_GT(ck_bytes, snap_bytes + 4096);
  // a limit above every snapshot (their particle counts vary by a few) but below the checkpoint
  const int rc = run_with_file_size_limit(dir, snap_bytes + 2048, err);
  EXPECT_EQ(rc, kExitOutput) << err;
  EXPECT_NE(err.find("checkpoint.bin.tmp: write failed"), std::string::npos) << err;
  EXPECT_NE(err.find("file size limit"), std::string::npos) << err;
  EXPECT_NE(err.find((dir / "out").string()), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(dir / "out" / "checkpoint.bin.tmp"));
  EXPECT_FALSE(fs::exists(dir / "out" / "checkpoint.bin"));
  EXPECT_NO_THROW(read_snapshot((dir / "out" / "snap_00000.bin").string(), test::kRho0));
  EXPECT_NE(slurp(dir / "out" / "run.log").find("file size limit"), std::string::npos);
}

TEST(OutputFailure, OutputDirectoryThatIsAFile) {
  const fs::path dir = fresh_dir("wcf_restart_outfile");
  make_flume_case(dir, 0.02, 0.01);
  spit(dir / "out", "not a directory\n");
  std::ostringstream err;
  EXPECT_EQ(run_case(dir.string(), quiet(), err), kExitOutput);
  EXPECT_NE(err.str().find((dir / "out").string() + ": exists and is not a directory"),
            std::string::npos)
      << err.str();
  EXPECT_EQ(slurp(dir / "out"), "not a directory\n");
}
