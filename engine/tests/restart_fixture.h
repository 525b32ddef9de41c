// The restart tests' fixture (test_restart.cpp on the CPU, test_cuda_restart.cpp on the GPU): a
// small flume case written to disk (open boundaries, waves on a current, Flather absorption at both
// ends, damping), file helpers, and comparisons of snapshots and log rows.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "core/particles.h"
#include "core/run_config.h"
#include "io/snapshot.h"
#include "test_util.h"

namespace wcf::test {

namespace fs = std::filesystem;

// A fresh, empty directory under the system temporary directory.
inline fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

inline std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

inline void spit(const fs::path& p, const std::string& s) {
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  f << s;
}

inline std::vector<std::string> lines_of(const fs::path& p) {
  std::ifstream f(p);
  std::vector<std::string> v;
  for (std::string l; std::getline(f, l);) v.push_back(l);
  return v;
}

// Every field of two particle sets equal, bit for bit.
inline void expect_same(const ParticleSet& a, const ParticleSet& b, const std::string& who = "") {
  ASSERT_EQ(a.size(), b.size()) << who;
  EXPECT_EQ(a.id, b.id) << who;
  EXPECT_EQ(a.type, b.type) << who;
  EXPECT_EQ(a.x, b.x) << who;
  EXPECT_EQ(a.z, b.z) << who;
  EXPECT_EQ(a.vx, b.vx) << who;
  EXPECT_EQ(a.vz, b.vz) << who;
  EXPECT_EQ(a.rho_dev, b.rho_dev) << who;
  EXPECT_EQ(a.gx, b.gx) << who;
  EXPECT_EQ(a.gz, b.gz) << who;
}

struct FlumeCase {
  RunConfig cfg;
  ParticleSet ps;
};

// Fluid [0, 1] x [0, 0.3] m at dp = 0.025 m carrying U = 0.1 m/s, bed of 5 layers under the
// buffers too (the solver creates the buffers' lattice), a wave of 0.01 m amplitude and 1 s
// period at the inlet, a uniform current at the outlet, Flather absorption at both ends and a
// damping zone on vz over [0.7, 1] m.
inline FlumeCase make_flume_case(const fs::path& dir, double t_end, double dt_out,
                                 const std::string& case_name = "restart_flume") {
  FlumeCase f;
  test::TankGeometry g;
  g.length = 1.0;
  g.depth = 0.3;
  g.dp = 0.025;
  RunConfig& c = f.cfg;
  c = test::tank_config(g);
  c.case_name = case_name;
  const double dp = g.dp, d = g.depth, U = 0.1;
  const int nb = 8;
  test::open_flume(c, g, nb);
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
  c.outlet_strip_end = c.outlet_x;  // the strip next to the outlet
  c.outlet_absorption_tau = c.absorption_tau;
  c.t_end = t_end;
  c.dt_out = dt_out;
  c.threads = 1;
  c.output_fields = {"x", "z", "vx", "vz", "rho", "p"};
  std::uint32_t id = 0;
  test::open_flume_lattice(f.ps, id, c, g, U, 5);
  spit(dir / "run.conf", format_run_config(c));
  write_snapshot((dir / "particles.bin").string(), f.ps, nullptr,
                 {"x", "z", "vx", "vz", "rho", "gx", "gz"}, test::kRho0, 0.0, 0);
  // inlet: one section, one height; zs = d + a sin(wt), u = U + a sqrt(g/d) sin(wt)
  const double a = 0.01, om = 2 * M_PI / 1.0, T = 2.0;
  const int rows = 101;
  std::ostringstream in;
  in << "# format = wcf-inlet 1\n# still_water_level = " << d << "\n# n_sections = 1\n"
     << "# x_sections = " << -0.5 * nb * dp << "\n# n_heights = 1\n# heights = " << 0.5 * d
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

inline std::vector<fs::path> snapshots_of(const fs::path& dir) {
  std::vector<fs::path> v;
  for (const auto& e : fs::directory_iterator(dir / "out"))
    if (e.path().filename().string().rfind("snap_", 0) == 0) v.push_back(e.path());
  std::sort(v.begin(), v.end());
  return v;
}

// log.csv rows without the wall-time columns (wall_s, steps_per_s, interactions_per_s).
inline std::vector<std::string> csv_rows_without_wall(const fs::path& p) {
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

inline std::string step_of(const std::string& row) {
  const auto a = row.find(','), b = row.find(',', a + 1);
  return row.substr(a + 1, b - a - 1);
}

}  // namespace wcf::test
