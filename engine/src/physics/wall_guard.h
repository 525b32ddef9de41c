// Wall guard: a penalty that pushes a fluid particle back out of an mDBC wall it has entered.
// Not in the paper (docs/stability.md, "The wall guard").
//
// Why: mDBC gives a boundary particle the density extrapolated from its ghost node, mirrored into
// the fluid (physics/mdbc.h). A fluid particle that has got past the wall surface is invisible to
// those extrapolations: what pushes it back is only the (near hydrostatic) pressure of the
// boundary particles around it, which, in a still tank, returns one that rests 1 dp inside but
// not one that arrives at 1 m/s (engine/tests/test_wall_guard.cpp); it goes on through the bed
// and leaves the domain. Seen next to the inlet when fluid is squeezed against the bed by the
// (kinematic) buffer.
//
// The wall surface as boundary particle b sees it is the plane half-way to its ghost node:
//   n_b = g_b / |g_b|,   s_ab = (r_a - r_b) . n_b - |g_b| / 2   (s < 0: a is inside the wall);
// on a flat wall every boundary particle gives the same s (at a corner the corner particle's
// diagonal ghost gives a chamfer). Each boundary neighbour b closer than 0.75 dp (the guard
// radius) with s_ab < 0 adds a critically damped spring along n_b:
//   a_guard = -(K s_ab + 2 sqrt(K) v_a . n_b) n_b,   K = kappa c0^2 / dp^2   (walls are at rest).
// A particle inside a wall always has such a neighbour (no point of the boundary lattice, of
// spacing dp, is farther than dp / sqrt(2) from a site): 1 or 2 just below the surface, up to 4
// deeper. A particle of a healthy flow has none with s < 0 (the first fluid layer sits dp/2 above
// the surface, dp from the first boundary layer), so the guard costs one comparison per pair
// and changes nothing there. K is the stiffness of the pressure response to a compression of
// order -s/dp. A particle reaching the surface at speed v stops within ~v dp / (sqrt(kappa) c0)
// (0.01 dp at 1 m/s for c0 = 110 m/s, kappa = 0.1) and comes back out without a kick (critical
// damping); the spring's time 1 / sqrt(K) = dp / (sqrt(kappa) c0) is ~7 steps at CFL 0.2
// (sqrt(K) dt = 0.13; with 4 contributors the damping term is 4 x 2 sqrt(K) dt = 1.1 < 2), so the
// explicit update is stable and the time step is left alone.
#pragma once

#include <cmath>

#include "core/types.h"

namespace wcf {

// The guard radius in units of dp (see above).
constexpr double kWallGuardRadius = 0.75;

// Signed distance of a fluid particle at offset (dx, dz) = r_a - r_b from the wall surface of
// boundary particle b with ghost offset (gx, gz) (> 0 outside the wall), and the unit normal.
// False when b has no ghost node (DBC).
WCF_HD inline bool wall_surface_distance(float dx, float dz, float gx, float gz, float& s,
                                         float& nx, float& nz) {
  const float g2 = gx * gx + gz * gz;
  if (!(g2 > 0.f)) return false;
  const float gl = sqrtf(g2);
  nx = gx / gl;
  nz = gz / gl;
  s = dx * nx + dz * nz - 0.5f * gl;
  return true;
}

// Adds the guard's acceleration on a fluid particle with velocity (vx, vz) at offset (dx, dz)
// from a boundary neighbour b (ghost offset (gx, gz)) to (ax, az); k = K above.
// No-op when the particle is outside the wall, when k = 0 or when b has no ghost node.
WCF_HD inline void wall_guard_accel(float dx, float dz, float gx, float gz, float vx, float vz,
                                    float k, float& ax, float& az) {
  float s = 0.f, nx = 0.f, nz = 0.f;
  if (!(k > 0.f) || !wall_surface_distance(dx, dz, gx, gz, s, nx, nz) || s >= 0.f) return;
  const float an = -(k * s + 2.f * sqrtf(k) * (vx * nx + vz * nz));
  ax += an * nx;
  az += an * nz;
}

}  // namespace wcf
