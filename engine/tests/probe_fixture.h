// The probe tests' fixture (test_probe.cpp on the CPU, test_cuda_probes.cpp on the GPU): a small
// still-water tank case with an eta probe and a velocity probe written to disk, and file helpers.
#pragma once

#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "core/run_config.h"
#include "io/snapshot.h"
#include "test_util.h"

namespace wcf::probe_fixture {

// An empty directory wcf_probe_NAME in the temporary directory.
inline std::filesystem::path fresh(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("wcf_probe_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

inline void spit(const std::filesystem::path& p, const std::string& s) { std::ofstream(p, std::ios::binary) << s; }

inline std::vector<std::string> lines(const std::string& s) {
  std::vector<std::string> v;
  std::stringstream ss(s);
  for (std::string l; std::getline(ss, l);) v.push_back(l);
  return v;
}

// A small still-water tank (0.4 m x 0.2 m, dp 0.02 m) with an eta probe and a velocity probe
// sampled every probe_dt; outputs every 0.02 s (so most probe times are not output times).
inline std::filesystem::path probe_tank(const std::string& name, double t_end, double probe_dt) {
  const std::filesystem::path dir = fresh(name);
  test::TankGeometry g;
  g.length = 0.4;
  g.depth = 0.2;
  g.wall_top = 0.3;
  RunConfig c = test::tank_config(g);
  c.t_end = t_end;
  c.dt_out = 0.02;
  c.threads = 1;
  c.probes_file = "probes.csv";
  c.probe_dt = probe_dt;
  const ParticleSet ps = test::still_water_tank(c, g);
  spit(dir / "run.conf", format_run_config(c));
  write_snapshot((dir / "particles.bin").string(), ps, nullptr,
                 {"id", "type", "x", "z", "vx", "vz", "rho", "gx", "gz"}, test::kRho0, 0.0, 0);
  spit(dir / "probes.csv", "name,kind,x,z\nmid,eta,0.2,\nv,velocity,0.2,0.1\n");
  return dir;
}

}  // namespace wcf::probe_fixture
