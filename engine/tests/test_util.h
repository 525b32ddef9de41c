// Test-only helpers: a resolved configuration and a still-water tank generator.
#pragma once

#include <cmath>
#include <random>
#include <string>

#include "core/particles.h"
#include "core/run_config.h"
#include "physics/eos.h"

namespace wcf::test {

struct TankGeometry {
  double length = 2.0;  // water length [m]
  double depth = 0.5;   // d [m]
  double dp = 0.02;
  int layers = 5;       // boundary layers
  double wall_top = 0.6;
};

// Reference density of the test configurations (particle files carry rho, the engine rho - rho0).
constexpr double kRho0 = 1000.0;

inline RunConfig tank_config(const TankGeometry& g, EosKind eos = EosKind::morris,
                             BoundaryKind bc = BoundaryKind::mdbc,
                             DiffusionKind ddt = DiffusionKind::fourtakas) {
  RunConfig c;
  c.format = "wcf-run 1";
  c.case_name = "test_tank";
  c.particles_file = "particles.bin";
  c.gravity = 9.81;
  c.rho0 = kRho0;
  c.c0 = 10.0 * std::sqrt(c.gravity * g.depth);
  c.eos = eos;
  c.tait_gamma = 7.0;
  c.dp = g.dp;
  c.h = 1.5 * std::sqrt(2.0) * g.dp;
  c.mass_fluid = c.rho0 * g.dp * g.dp;
  c.mass_boundary = c.mass_fluid;
  c.visc_alpha = 0.01;
  c.density_diffusion = ddt;
  c.delta = 0.1;
  c.boundary = bc;
  c.mdbc_det_min = 1e-3;
  c.cfl = 0.2;
  c.still_water_level = g.depth;
  const double pad = (g.layers + 5) * g.dp;
  c.domain_xmin = -pad;
  c.domain_xmax = g.length + pad;
  c.domain_zmin = -pad;
  c.domain_zmax = g.wall_top + 0.5;
  c.rho_min = 900.0;
  c.rho_max = 1100.0;
  c.t_end = 0.3;
  c.dt_out = 0.1;
  c.output_fields = {"x", "z", "vx", "vz", "rho", "p"};
  c.threads = 0;
  return c;
}

// Hydrostatic density deviation rho - rho0 at height z for the configured EOS (0 above the surface).
inline float hydrostatic_dev(const RunConfig& c, double z) {
  const double p = c.rho0 * c.gravity * std::max(0.0, c.still_water_level - z);
  if (c.eos == EosKind::morris) return EosMorris::make(c.rho0, c.c0, c.gravity).dev_from_pressure(float(p));
  return EosTait::make(c.rho0, c.c0, c.tait_gamma, c.gravity).dev_from_pressure(float(p));
}

// Still water in a tank: fluid at (i+1/2, j+1/2) dp over [0, L] x [0, d]; bed and walls of
// `layers` boundary layers at dp/2 + k dp outside the interfaces x = 0, x = L, z = 0;
// mDBC ghost offsets mirror each boundary particle across the interface(s) it lies behind.
inline ParticleSet still_water_tank(const RunConfig& c, const TankGeometry& g) {
  ParticleSet ps;
  std::uint32_t id = 0;
  const int nx = static_cast<int>(std::lround(g.length / g.dp));
  const int nz = static_cast<int>(std::lround(g.depth / g.dp));
  const int nwall = static_cast<int>(std::lround(g.wall_top / g.dp));
  for (int j = 0; j < nz; ++j)
    for (int i = 0; i < nx; ++i) {
      const double x = (i + 0.5) * g.dp, z = (j + 0.5) * g.dp;
      ps.push_back(id++, kFluid, x, z, 0.f, 0.f, hydrostatic_dev(c, z));
    }
  auto add_boundary = [&](double x, double z) {
    float gx = 0.f, gz = 0.f;
    if (x < 0) gx = static_cast<float>(-2.0 * x);
    if (x > g.length) gx = static_cast<float>(2.0 * (g.length - x));
    if (z < 0) gz = static_cast<float>(-2.0 * z);
    ps.push_back(id++, kBoundary, x, z, 0.f, 0.f, hydrostatic_dev(c, z), gx, gz);
  };
  for (int k = 0; k < g.layers; ++k)  // bed incl. corners
    for (int i = -g.layers; i < nx + g.layers; ++i) add_boundary((i + 0.5) * g.dp, -(k + 0.5) * g.dp);
  for (int k = 0; k < g.layers; ++k)  // walls
    for (int j = 0; j < nwall; ++j) {
      add_boundary(-(k + 0.5) * g.dp, (j + 0.5) * g.dp);
      add_boundary(g.length + (k + 0.5) * g.dp, (j + 0.5) * g.dp);
    }
  return ps;
}

// The still tank with random fluid velocities, uniform in [-amplitude, amplitude] per component
// (boundary particles stay at rest): a state with motion in every pair term.
inline ParticleSet stirred_tank(const RunConfig& c, const TankGeometry& g, unsigned seed,
                                float amplitude = 0.1f) {
  ParticleSet ps = still_water_tank(c, g);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-amplitude, amplitude);
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.type[i] == kFluid) {
      ps.vx[i] = u(rng);
      ps.vz[i] = u(rng);
    }
  return ps;
}

// An open flume over [0, L] x [0, d] (the three open-boundary test fixtures): open boundaries at
// x = 0 and x = L with `buffer_layers` layers, inlet.dat / current.dat, outlet level d, the
// domain box a buffer width + 0.2 m beyond the flume and 0.4 m above the surface. Sets only
// these fields of c (absorption, damping, output as the caller wants).
inline void open_flume(RunConfig& c, const TankGeometry& g, int buffer_layers) {
  const double w = buffer_layers * g.dp;
  c.domain_xmin = -w - 0.2;
  c.domain_xmax = g.length + w + 0.2;
  c.domain_zmin = -0.2;
  c.domain_zmax = g.depth + 0.4;
  c.open_boundaries = true;
  c.inlet_x = 0.0;
  c.outlet_x = g.length;
  c.buffer_layers = buffer_layers;
  c.inlet_file = "inlet.dat";
  c.current_file = "current.dat";
  c.outlet_level = g.depth;
  c.obc_det_min = 1e-3;
}

// Its particles: fluid at (i+1/2, j+1/2) dp moving at (U, 0), hydrostatic; a bed of `bed_layers`
// layers under the flume and both buffers (mDBC ghosts mirrored across z = 0). Ids from `id`.
inline void open_flume_lattice(ParticleSet& ps, std::uint32_t& id, const RunConfig& c, const TankGeometry& g,
                               double U, int bed_layers) {
  const double dp = g.dp;
  const int nx = static_cast<int>(std::lround(g.length / dp));
  const int nz = static_cast<int>(std::lround(g.depth / dp));
  for (int j = 0; j < nz; ++j)
    for (int i = 0; i < nx; ++i) {
      const double z = (j + 0.5) * dp;
      ps.push_back(id++, kFluid, (i + 0.5) * dp, z, float(U), 0.f, hydrostatic_dev(c, z));
    }
  for (int k = 0; k < bed_layers; ++k)
    for (int i = -c.buffer_layers; i < nx + c.buffer_layers; ++i) {
      const double z = -(k + 0.5) * dp;
      ps.push_back(id++, kBoundary, (i + 0.5) * dp, z, 0.f, 0.f, hydrostatic_dev(c, z), 0.f, float(-2.0 * z));
    }
}

}  // namespace wcf::test
