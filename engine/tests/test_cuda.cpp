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
