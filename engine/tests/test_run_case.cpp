// End-to-end: case directory -> wcf-engine -> out/ (snapshots, run.log, log.csv), exit codes.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "app/simulation.h"
#include "io/snapshot.h"
#include "test_util.h"

using namespace wcf;
namespace fs = std::filesystem;

namespace {

void write_run_conf(const fs::path& dir, const RunConfig& c) {
  std::ofstream f(dir / "run.conf");
  f << format_run_config(c);
}

// A small tank case (0.4 m x 0.2 m) in a fresh directory.
fs::path make_case(const std::string& name, RunConfig& c, ParticleSet& ps) {
  const fs::path dir = fs::temp_directory_path() / ("wcf_case_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  test::TankGeometry g;
  g.length = 0.4;
  g.depth = 0.2;
  g.wall_top = 0.3;
  c = test::tank_config(g);
  c.t_end = 0.05;
  c.dt_out = 0.02;
  c.output_fields = {"x", "z", "vx", "vz", "rho", "p"};
  c.threads = 2;
  ps = test::still_water_tank(c, g);
  return dir;
}

void write_case(const fs::path& dir, const RunConfig& c, const ParticleSet& ps) {
  write_run_conf(dir, c);
  write_snapshot((dir / "particles.bin").string(), ps, nullptr,
                 {"x", "z", "vx", "vz", "rho", "gx", "gz"}, test::kRho0, 0.0, 0);
}

std::vector<std::string> lines_of(const fs::path& p) {
  std::ifstream f(p);
  std::vector<std::string> v;
  for (std::string l; std::getline(f, l);) v.push_back(l);
  return v;
}

}  // namespace

TEST(RunCase, WritesSnapshotsAndLogs) {
  RunConfig c;
  ParticleSet ps;
  const fs::path dir = make_case("ok", c, ps);
  write_case(dir, c, ps);
  std::ostringstream err;
  ASSERT_EQ(run_case(dir.string(), RunOptions{}, err), kExitOk) << err.str();
  // outputs at t = 0, 0.02, 0.04 (the step crossing each output time writes it)
  for (int k = 0; k < 3; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "snap_%05d.bin", k);
    const Snapshot s = read_snapshot((dir / "out" / name).string(), test::kRho0);
    EXPECT_EQ(s.particles.size(), ps.size());
    EXPECT_TRUE(s.has("p") && s.has("id") && s.has("type") && !s.has("gx"));
    EXPECT_GE(s.time, 0.02 * k - 1e-12);
    EXPECT_LT(s.time, 0.02 * k + 0.001);
    EXPECT_EQ(s.particles.count_by_type(), ps.count_by_type());
  }
  EXPECT_FALSE(fs::exists(dir / "out" / "snap_00003.bin"));
  const auto csv = lines_of(dir / "out" / "log.csv");
  ASSERT_GE(csv.size(), 5u);  // header, t = 0, 0.02, 0.04, final (t_end)
  EXPECT_EQ(csv[0].rfind("time,step,dt,n_fluid,n_boundary,n_inlet,n_outlet,wall_s,steps_per_s,"
                         "interactions_per_s", 0), 0u);
  EXPECT_EQ(csv.back().rfind("0.05,", 0), 0u) << csv.back();
  const auto log = lines_of(dir / "out" / "run.log");
  ASSERT_FALSE(log.empty());
  EXPECT_NE(log.back().find("finished"), std::string::npos);
}

TEST(RunCase, InstabilityNamesParticleAndKeepsSnapshots) {
  RunConfig c;
  ParticleSet ps;
  const fs::path dir = make_case("unstable", c, ps);
  c.dt_out = 0.002;
  c.t_end = 0.2;
  // a lone fluid particle above the water thrown upwards at 30 m/s leaves the box
  // (z > 0.8 m) after ~0.003 s, i.e. after the first output at 0.002 s
  ps.push_back(999999, kFluid, 0.2, 0.7, 0.f, 30.f, 0.f);
  const std::size_t victim = ps.size() - 1;
  write_case(dir, c, ps);
  std::ostringstream err;
  ASSERT_EQ(run_case(dir.string(), RunOptions{}, err), kExitInstability);
  const std::string msg = err.str();
  EXPECT_NE(msg.find("left the domain"), std::string::npos) << msg;
  EXPECT_NE(msg.find("particle id " + std::to_string(ps.id[victim]) + " (type 0)"), std::string::npos)
      << msg;
  EXPECT_NE(msg.find("step"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "out" / "snap_00000.bin"));
  EXPECT_TRUE(fs::exists(dir / "out" / "snap_00001.bin"));
  const auto log = lines_of(dir / "out" / "run.log");
  EXPECT_NE(log.back().find("instability"), std::string::npos);
  // the state of the failing step: the particle is outside the box there, after the last snapshot
  EXPECT_NE(msg.find("the state at the failure: "), std::string::npos) << msg;
  const Snapshot f = read_snapshot((dir / "out" / "failure.bin").string(), test::kRho0);
  EXPECT_EQ(f.particles.size(), ps.size());
  bool found = false;
  for (std::size_t i = 0; i < f.particles.size(); ++i) {
    if (f.particles.id[i] != ps.id[victim]) continue;
    found = true;
    EXPECT_GT(f.particles.z[i], 0.8) << "the victim is above the box in the failure state";
  }
  EXPECT_TRUE(found);
  auto snap = [&](int k) {
    char name[32];
    std::snprintf(name, sizeof name, "snap_%05d.bin", k);
    return dir / "out" / name;
  };
  int last = 0;
  while (fs::exists(snap(last + 1))) ++last;
  EXPECT_GT(f.time, read_snapshot(snap(last).string(), test::kRho0).time);
}

TEST(RunCase, BadInputExitsWithTwo) {
  RunConfig c;
  ParticleSet ps;
  const fs::path dir = make_case("bad", c, ps);
  write_case(dir, c, ps);
  int lines = 0;
  {
    std::ifstream in(dir / "run.conf");
    for (std::string l; std::getline(in, l);) ++lines;
  }
  {
    std::ofstream f(dir / "run.conf", std::ios::app);
    f << "bogus = 1\n";
  }
  std::ostringstream err;
  EXPECT_EQ(run_case(dir.string(), RunOptions{}, err), kExitBadInput);
  const std::string where = "run.conf:" + std::to_string(lines + 1) + ": unknown key 'bogus'";
  EXPECT_NE(err.str().find(where), std::string::npos) << err.str();
  // mDBC without ghost offsets in the particle file
  write_run_conf(dir, c);
  write_snapshot((dir / "particles.bin").string(), ps, nullptr, {"x", "z", "vx", "vz", "rho"}, test::kRho0, 0, 0);
  std::ostringstream err2;
  EXPECT_EQ(run_case(dir.string(), RunOptions{}, err2), kExitBadInput);
  EXPECT_NE(err2.str().find("'gx'"), std::string::npos) << err2.str();
  // every bad particle is reported, one line each
  write_run_conf(dir, c);
  ParticleSet bad = ps;
  bad.rho_dev[0] = std::nanf("");
  bad.x[1] = 1e6;
  bad.id[2] = bad.id[3];
  write_snapshot((dir / "particles.bin").string(), bad, nullptr,
                 {"x", "z", "vx", "vz", "rho", "gx", "gz"}, test::kRho0, 0, 0);
  std::ostringstream err3;
  EXPECT_EQ(run_case(dir.string(), RunOptions{}, err3), kExitBadInput);
  const std::string m = err3.str();
  EXPECT_NE(m.find("particles.bin: 3 problems"), std::string::npos) << m;
  EXPECT_NE(m.find("particle 0 (id 0, type 0)"), std::string::npos) << m;
  EXPECT_NE(m.find("particle 1 (id 1, type 0)"), std::string::npos) << m;
  EXPECT_NE(m.find("particle 3 (id 3, type 0): duplicate id"), std::string::npos) << m;
  EXPECT_FALSE(fs::exists(dir / "out" / "snap_00000.bin"));
}

TEST(RunCase, ExecutableHelpAndMaxSteps) {
  EXPECT_EQ(std::system(WCF_ENGINE_EXE " --help > /dev/null"), 0);
  EXPECT_NE(std::system(WCF_ENGINE_EXE " --frobnicate 2> /dev/null"), 0);
  RunConfig c;
  ParticleSet ps;
  const fs::path dir = make_case("exe", c, ps);
  write_case(dir, c, ps);
  const std::string cmd = std::string(WCF_ENGINE_EXE) + " " + dir.string() + " --threads 1 --max-steps 5";
  EXPECT_EQ(std::system(cmd.c_str()), 0);
  const auto csv = lines_of(dir / "out" / "log.csv");
  ASSERT_EQ(csv.size(), 3u);  // header, t = 0, after 5 steps
  EXPECT_NE(csv.back().find(",5,"), std::string::npos) << csv.back();
  // --cell-reach: 1..4 accepted and named in run.log; anything else is bad input (exit 2)
  const std::string reach4 = std::string(WCF_ENGINE_EXE) + " " + dir.string() +
                             " --threads 1 --max-steps 5 --cell-reach 4 > /dev/null";
  EXPECT_EQ(std::system(reach4.c_str()), 0);
  const auto log = lines_of(dir / "out" / "run.log");
  ASSERT_FALSE(log.empty());
  EXPECT_NE(log.front().find("cell reach 4"), std::string::npos) << log.front();
  for (const char* bad : {"5", "-1", "two"}) {
    const std::string cmd_bad = std::string(WCF_ENGINE_EXE) + " " + dir.string() + " --cell-reach " +
                                bad + " 2> /dev/null";
    const int st = std::system(cmd_bad.c_str());
    EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 2) << bad;
  }
}
