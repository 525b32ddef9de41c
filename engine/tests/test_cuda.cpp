// CUDA skeleton: the device force evaluation equals the CPU one (same physics functions).
// Skipped when no CUDA device is present (it always compiles and links when nvcc exists).
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "backend/cpu/solver_cpu.h"
#include "backend/cuda/solver_cuda.h"
#include "physics/wall_guard.h"
#include "test_util.h"

using namespace wcf;

TEST(Cuda, ForceEvaluationMatchesCpu) {
  if (!cuda::device_available()) GTEST_SKIP() << "no CUDA device";
  // cell reach 1 and 2 on both: the GPU's 3- and 5-row split gathers; 4 on both (both
  // backends' default): the GPU's widest stencil (the plain gather, 9-row candidate ranges of
  // the ghost-node gathers)
  for (int reach : {1, 2, 4})
  for (BoundaryKind bc : {BoundaryKind::mdbc, BoundaryKind::dbc}) {
    test::TankGeometry g;
    RunConfig c = test::tank_config(g, EosKind::tait, bc);
    c.cell_reach = reach;
    const ParticleSet ps = test::stirred_tank(c, g, 1);
    const InteractionFields gpu = cuda::evaluate_forces(c, ps);
    auto cpu_solver = make_cpu_solver(c, ps);
    InteractionFields cpu;
    cpu_solver->evaluate_forces(cpu);
    const ParticleSet& order = cpu_solver->particles();  // CPU order; the GPU kept ps order
    std::map<std::uint32_t, std::size_t> gpu_index;
    for (std::size_t i = 0; i < ps.size(); ++i) gpu_index[ps.id[i]] = i;
    EXPECT_EQ(gpu.pairs, cpu.pairs);
    double max_err = 0, scale = 0, max_drho = 0;
    for (std::size_t i = 0; i < order.size(); ++i) {
      const std::size_t j = gpu_index.at(order.id[i]);
      max_drho = std::max(max_drho, double(std::fabs(gpu.rho_dev[j] - cpu.rho_dev[i])));
      max_err = std::max({max_err, double(std::fabs(gpu.ax[j] - cpu.ax[i])),
                          double(std::fabs(gpu.az[j] - cpu.az[i]))});
      scale = std::max(scale, double(std::hypot(cpu.ax[i], cpu.az[i])));
      EXPECT_NEAR(gpu.rho_dev[j], cpu.rho_dev[i], 1e-4);
      EXPECT_NEAR(gpu.drho[j], cpu.drho[i], 1e-3 * (1.0 + std::fabs(cpu.drho[i])));
    }
    // Pressure turns the float32 rounding of the boundary density (the GPU sums neighbours in
    // another order) into accelerations by c0^2 / rho. With float32 rho (H200, 2026-12-12):
    // 4.7e-4 of max |a| with mDBC, 2e-5 with DBC. With rho - rho0 (b2d7c66; H100, 2026-12-14,
    // docs/data/gpu-h100/gpu-check-2026-12-14-rhodev): 2.2e-5 and 2.6e-5 of max |a|, boundary
    // density within 4.8e-6 kg/m^3. Bounds: 2e-4 of max |a| and 1e-4 kg/m^3, ~10x and ~20x those.
    EXPECT_LT(max_err, 2e-4 * scale);
    std::printf("[cuda] cell reach %d, bc %d: pairs %llu, max |a| error %.3g of %.3g, max |rho| "
                "difference %.3g kg/m^3\n", reach, int(bc), static_cast<unsigned long long>(cpu.pairs),
                max_err, scale, max_drho);
  }
}

// The wall guard on the device: fluid particles put inside the bed and the side wall of a still
// tank get the CPU's accelerations, and the guard's part (kappa 0.1 minus kappa 0) is the sum of
// wall_guard_accel over the boundary particles within the guard radius (1 to 4 of them here).
TEST(Cuda, WallGuardMatchesCpu) {
  if (!cuda::device_available()) GTEST_SKIP() << "no CUDA device";
  test::TankGeometry g;
  g.length = 0.4;
  g.depth = 0.2;
  RunConfig c = test::tank_config(g);
  ParticleSet ps = test::still_water_tank(c, g);
  // bottom-row particles at x = 0.11, 0.21, 0.31 m into the bed; the one at x = 0.01 into the wall
  const double from_x[] = {0.11, 0.21, 0.31, 0.01};
  const double to_x[] = {0.11, 0.20, 0.31, -0.4 * g.dp}, to_z[] = {-0.3 * g.dp, -1.0 * g.dp, -0.05 * g.dp, 0.09};
  const float to_vx[] = {0.f, 0.2f, 0.f, -0.3f}, to_vz[] = {-0.5f, 0.f, -1.f, 0.f};
  std::vector<std::uint32_t> moved;
  for (int q = 0; q < 4; ++q)
    for (std::size_t i = 0; i < ps.size(); ++i)
      if (ps.type[i] == kFluid && ps.z[i] < g.dp && std::fabs(ps.x[i] - from_x[q]) < 1e-9) {
        ps.x[i] = to_x[q];
        ps.z[i] = to_z[q];
        ps.vx[i] = to_vx[q];
        ps.vz[i] = to_vz[q];
        moved.push_back(static_cast<std::uint32_t>(i));
        break;
      }
  ASSERT_EQ(moved.size(), 4u);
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
  const float k = static_cast<float>(c.wall_guard * c.c0 * c.c0 / (g.dp * g.dp));
  const double radius = kWallGuardRadius * g.dp;
  for (std::uint32_t j : moved) {
    const std::size_t i = cpu_index.at(ps.id[j]);
    const double scale = std::hypot(cpu.ax[i], cpu.az[i]);
    EXPECT_NEAR(gpu.ax[j], cpu.ax[i], 1e-3 * scale) << "particle " << ps.id[j];
    EXPECT_NEAR(gpu.az[j], cpu.az[i], 1e-3 * scale) << "particle " << ps.id[j];
    float ex = 0.f, ez = 0.f;
    int close = 0;
    for (std::size_t b = 0; b < ps.size(); ++b) {
      if (ps.type[b] != kBoundary) continue;
      const float dx = static_cast<float>(ps.x[j] - ps.x[b]), dz = static_cast<float>(ps.z[j] - ps.z[b]);
      if (std::hypot(dx, dz) >= radius) continue;
      ++close;
      wall_guard_accel(dx, dz, ps.gx[b], ps.gz[b], ps.vx[j], ps.vz[j], k, ex, ez);
    }
    const double gx = gpu.ax[j] - gpu_off.ax[j], gz = gpu.az[j] - gpu_off.az[j];
    const double mag = std::hypot(ex, ez);
    EXPECT_GT(mag, 0.0);
    EXPECT_NEAR(gx, ex, 1e-3 * mag + 1e-3 * scale) << "particle " << ps.id[j];
    EXPECT_NEAR(gz, ez, 1e-3 * mag + 1e-3 * scale) << "particle " << ps.id[j];
    std::printf("[cuda] wall guard on particle %u (%d close boundary particles): (%.4g, %.4g), "
                "expected (%.4g, %.4g), |a| %.4g\n", ps.id[j], close, gx, gz, ex, ez, scale);
  }
}
