// CUDA skeleton: the device force evaluation equals the CPU one (same physics functions).
// Skipped when no CUDA device is present (it always compiles and links when nvcc exists).
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>

#include "backend/cpu/solver_cpu.h"
#include "backend/cuda/solver_cuda.h"
#include "test_util.h"

using namespace wcf;

TEST(Cuda, ForceEvaluationMatchesCpu) {
  if (!cuda::device_available()) GTEST_SKIP() << "no CUDA device";
  for (BoundaryKind bc : {BoundaryKind::mdbc, BoundaryKind::dbc}) {
    test::TankGeometry g;
    const RunConfig c = test::tank_config(g, EosKind::tait, bc);
    ParticleSet ps = test::still_water_tank(c, g);
    std::mt19937 rng(1);
    std::uniform_real_distribution<float> u(-0.1f, 0.1f);
    for (std::size_t i = 0; i < ps.size(); ++i)
      if (ps.type[i] == kFluid) {
        ps.vx[i] = u(rng);
        ps.vz[i] = u(rng);
      }
    const InteractionFields gpu = cuda::evaluate_forces(c, ps);
    auto cpu_solver = make_cpu_solver(c, ps);
    InteractionFields cpu;
    cpu_solver->evaluate_forces(cpu);
    const ParticleSet& order = cpu_solver->particles();  // CPU order; the GPU kept ps order
    std::map<std::uint32_t, std::size_t> gpu_index;
    for (std::size_t i = 0; i < ps.size(); ++i) gpu_index[ps.id[i]] = i;
    EXPECT_EQ(gpu.pairs, cpu.pairs);
    double max_err = 0, scale = 0;
    for (std::size_t i = 0; i < order.size(); ++i) {
      const std::size_t j = gpu_index.at(order.id[i]);
      max_err = std::max({max_err, double(std::fabs(gpu.ax[j] - cpu.ax[i])),
                          double(std::fabs(gpu.az[j] - cpu.az[i]))});
      scale = std::max(scale, double(std::hypot(cpu.ax[i], cpu.az[i])));
      EXPECT_NEAR(gpu.rho[j], cpu.rho[i], 1e-3);
      EXPECT_NEAR(gpu.drho[j], cpu.drho[i], 1e-3 * (1.0 + std::fabs(cpu.drho[i])));
    }
    // Pressure turns the float32 rounding of the boundary density (|drho| <= 1e-3 above; the
    // GPU sums neighbours in another order) into accelerations by c0^2 / rho: measured on an
    // H200 (2026-12-12) 4.7e-4 of max |a| with mDBC and 2e-5 with DBC, hence 1e-3 (the first
    // estimate, 1e-4, predated any GPU run).
    EXPECT_LT(max_err, 1e-3 * scale);
    std::printf("[cuda] bc %d: pairs %llu, max |a| error %.3g of %.3g\n", int(bc),
                static_cast<unsigned long long>(cpu.pairs), max_err, scale);
  }
}

// The wall guard on the device (the row-split gather applies it once, from the nearest boundary
// neighbour of its three rows): fluid particles put inside the bed and the side wall of a still
// tank get the CPU's accelerations, and the guard's part is K (-s) n as on the CPU.
TEST(Cuda, WallGuardMatchesCpu) {
  if (!cuda::device_available()) GTEST_SKIP() << "no CUDA device";
  test::TankGeometry g;
  g.length = 0.4;
  g.depth = 0.2;
  RunConfig c = test::tank_config(g);
  ParticleSet ps = test::still_water_tank(c, g);
  // bottom-row particles at x = 0.11, 0.21, 0.31 m into the bed; the one at x = 0.01 into the wall
  struct Intruder {
    double x, z;
    float vx, vz;
  };
  const Intruder put[] = {{0.11, -0.3 * g.dp, 0.f, -0.5f}, {0.20, -1.0 * g.dp, 0.2f, 0.f},
                          {0.31, -0.05 * g.dp, 0.f, -1.f}, {-0.4 * g.dp, 0.09, -0.3f, 0.f}};
  std::vector<std::uint32_t> ids;
  int k = 0;
  for (std::size_t i = 0; i < ps.size() && k < 4; ++i) {
    if (ps.type[i] != kFluid || ps.z[i] > g.dp) continue;
    const double xs[] = {0.11, 0.21, 0.31, 0.01};
    for (int q = 0; q < 4; ++q)
      if (std::fabs(ps.x[i] - xs[q]) < 1e-9) {
        ps.x[i] = put[q].x;
        ps.z[i] = put[q].z;
        ps.vx[i] = put[q].vx;
        ps.vz[i] = put[q].vz;
        ids.push_back(ps.id[i]);
        ++k;
      }
  }
  ASSERT_EQ(ids.size(), 4u);
  RunConfig off = c;
  off.wall_guard = 0.0;
  const InteractionFields gpu = cuda::evaluate_forces(c, ps);
  const InteractionFields gpu_off = cuda::evaluate_forces(off, ps);
  auto cpu_solver = make_cpu_solver(c, ps);
  InteractionFields cpu;
  cpu_solver->evaluate_forces(cpu);
  const ParticleSet& order = cpu_solver->particles();
  std::map<std::uint32_t, std::size_t> cpu_index;
  for (std::size_t i = 0; i < order.size(); ++i) cpu_index[order.id[i]] = i;
  const double kk = c.wall_guard * c.c0 * c.c0 / (g.dp * g.dp);
  for (std::uint32_t id : ids) {
    std::size_t j = 0;
    while (ps.id[j] != id) ++j;
    const std::size_t i = cpu_index.at(id);
    const double scale = std::hypot(cpu.ax[i], cpu.az[i]);
    EXPECT_NEAR(gpu.ax[j], cpu.ax[i], 1e-3 * scale) << "particle " << id;
    EXPECT_NEAR(gpu.az[j], cpu.az[i], 1e-3 * scale) << "particle " << id;
    // the guard's part: along the normal of the wall it is in, once (not once per row)
    const bool in_wall = ps.x[j] < 0;
    const double s = in_wall ? ps.x[j] : ps.z[j];
    const double v = in_wall ? ps.vx[j] : ps.vz[j];
    const double expect = -(kk * s + 2.0 * std::sqrt(kk) * v);
    const double got = in_wall ? gpu.ax[j] - gpu_off.ax[j] : gpu.az[j] - gpu_off.az[j];
    EXPECT_NEAR(got, expect, 1e-3 * std::fabs(expect) + 1e-2 * scale) << "particle " << id;
    std::printf("[cuda] wall guard on particle %u: %.4g (expected %.4g), |a| %.4g\n", id, got,
                expect, scale);
  }
}
