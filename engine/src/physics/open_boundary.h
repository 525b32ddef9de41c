// Open inlet/outlet buffers (paper Sections 2.3 and 3.1; Tafuni et al. 2018; Verbrugge et
// al. 2019): per-particle functions for host and device. Backends only loop (docs/engine.md,
// "Open boundaries and damping").
//
// Geometry. A zone has an interface x_i, a width W = buffer_layers dp and a normal n pointing
// into the fluid: inlet n = +1 (buffer [x_i - W, x_i]), outlet n = -1 (buffer [x_i, x_i + W]).
// The depth of a point into the buffer is s = n (x_i - x): s < 0 fluid side, 0 <= s <= W in the
// buffer, s > W beyond its far side.
//
// Imposed quantities: horizontal velocity (inlet series / current profile), vz = 0 (Verbrugge
// et al. 2019: imposing the vertical orbital velocity gains nothing), surface height (buffer
// particles above it are inactive: outside the physics). Density: extrapolated from the fluid
// at the ghost node mirrored across the interface, x_g = 2 x_i - x, z_g = z, with the
// first-order corrected (Liu & Liu 2006) interpolation of mdbc.h:
//   rho_a = rho_g + (x_a - x_g) d rho/dx,
// Shepard where |det| < obc_det_min, hydrostatic from the imposed surface with no fluid
// neighbour; clamped to [rho_min, rho_max].
#pragma once

#include <cstdint>

#include "core/types.h"
#include "neighbour/cell_list.h"
#include "physics/inlet_profile.h"
#include "physics/interaction.h"
#include "physics/mdbc.h"

namespace wcf {

struct BufferZone {
  double x_iface = 0;  // interface (start of the fluid domain)
  double normal = 1;   // +1: fluid at x > x_iface (inlet); -1: fluid at x < x_iface (outlet)
  double width = 0;    // W = buffer_layers * dp
};

// Depth into the buffer (file comment).
WCF_HD inline double buffer_depth(const BufferZone& b, double x) {
  return b.normal * (b.x_iface - x);
}

// x of the ghost node mirrored across the interface.
WCF_HD inline double buffer_ghost_x(const BufferZone& b, double x) { return 2.0 * b.x_iface - x; }

// Everything the per-particle open-boundary functions need at one instant. Zone 0 is the
// inlet (particles of type kInlet), zone 1 the outlet (kOutlet).
struct ObcState {
  BufferZone zone[2];
  InletFrame inlet;     // inlet series at this instant
  float outlet_level;   // surface imposed at the outlet
  ProfileTable current; // U_c(z) imposed at the outlet
  float det_min;        // obc_det_min
  float rho_min, rho_max;
  // Flather correction added to the imposed velocity of each zone, uniform over the depth
  // (physics/absorbing_boundary.h; 0 without absorption).
  float absorb_du[2] = {0.f, 0.f};
};

WCF_HD inline int zone_of_type(std::uint8_t t) { return t == kOutlet ? 1 : 0; }
WCF_HD inline std::uint8_t type_of_zone(int k) { return k == 1 ? kOutlet : kInlet; }

// Imposed surface height of zone k at x.
WCF_HD inline float zone_surface(const ObcState& s, int k, double x) {
  if (k == 1) return s.outlet_level;
  const int sec = nearest_section(s.inlet, static_cast<float>(x - s.zone[0].x_iface));
  return s.inlet.zs[sec];
}

// Imposed horizontal velocity of zone k at (x, z) (with the absorbing correction, if any).
WCF_HD inline float zone_velocity(const ObcState& s, int k, double x, double z) {
  if (k == 1) return profile_linear(s.current, static_cast<float>(z)) + s.absorb_du[1];
  const int sec = nearest_section(s.inlet, static_cast<float>(x - s.zone[0].x_iface));
  return inlet_velocity(s.inlet, sec, static_cast<float>(z)) + s.absorb_du[0];
}

// Life-cycle decision of one particle between steps (docs/engine.md).
enum ObcAction : std::uint8_t {
  kObcKeep = 0,
  kObcToFluid,     // active buffer particle crossed into the fluid: becomes fluid; a new buffer
                   // particle is created at x - n W (the back of the buffer)
  kObcToBuffer,    // fluid entered a buffer below its surface: becomes buffer of that zone
  kObcRemove,      // buffer particle beyond the far side, or fluid entering above the surface
  kObcDeactivate,  // active buffer particle at or above the imposed surface: becomes inactive
  kObcActivate,    // inactive buffer particle below the imposed surface: becomes active
  kObcWrap,        // inactive particle beyond either end of its buffer: shifted by W back in
};

struct ObcDecision {
  std::uint8_t action = kObcKeep;
  std::uint8_t zone = 0;
};

// Active particle (in the physics) of type t at (x, z).
WCF_HD inline ObcDecision obc_classify_active(const ObcState& s, std::uint8_t t, double x,
                                              double z) {
  ObcDecision d;
  if (t == kBoundary) return d;
  if (t == kFluid) {
    for (int k = 0; k < 2; ++k) {
      if (buffer_depth(s.zone[k], x) >= 0.0) {
        d.zone = static_cast<std::uint8_t>(k);
        const bool below = z < zone_surface(s, k, x) && buffer_depth(s.zone[k], x) <= s.zone[k].width;
        d.action = below ? kObcToBuffer : kObcRemove;
        return d;
      }
    }
    return d;
  }
  const int k = zone_of_type(t);
  d.zone = static_cast<std::uint8_t>(k);
  const double depth = buffer_depth(s.zone[k], x);
  const bool below = z < zone_surface(s, k, x);
  if (depth < 0.0)
    d.action = below ? kObcToFluid : kObcDeactivate;
  else if (depth > s.zone[k].width)
    d.action = kObcRemove;
  else if (!below)
    d.action = kObcDeactivate;
  return d;
}

// Inactive buffer particle of type t at (x, z): recycled by W when it leaves either end
// (never converted to fluid, never removed), activated below the surface.
WCF_HD inline ObcDecision obc_classify_inactive(const ObcState& s, std::uint8_t t, double x,
                                                double z) {
  ObcDecision d;
  const int k = zone_of_type(t);
  d.zone = static_cast<std::uint8_t>(k);
  const double depth = buffer_depth(s.zone[k], x);
  if (depth < 0.0 || depth > s.zone[k].width)
    d.action = kObcWrap;
  else if (z < zone_surface(s, k, x))
    d.action = kObcActivate;
  return d;
}

// Refilling: a buffer particle that crosses into the fluid is replaced one buffer width behind
// it only if no particle of the buffer lies within kObcRefillGap * dp of that site. On a steady
// inflow the site is a lattice gap (its nearest neighbour is dp away) and is always filled; a
// particle that came into the buffer from the fluid and leaves it again (oscillating flow under
// waves, with or without a current) finds the lattice still there and is not replaced, so the
// buffer cannot accumulate particles.
constexpr double kObcRefillGap = 0.75;

WCF_HD inline bool obc_site_taken(double dx, double dz, double r) { return dx * dx + dz * dz < r * r; }

// x after a wrap: shifted by W back into the buffer.
WCF_HD inline double obc_wrapped_x(const BufferZone& b, double x) {
  return buffer_depth(b, x) < 0.0 ? x - b.normal * b.width : x + b.normal * b.width;
}

// Liu-Liu sums at the ghost node (xg, zg) over fluid (type 0) neighbours only (mdbc.h).
template <class Phys>
WCF_HD inline MdbcSums buffer_ghost_sums(double xg, double zg, const ParticleView& P,
                                         const CellGridView& G, const Phys& ph) {
  return ghost_node_sums(xg, zg, P, G, ph, [](std::uint8_t t) { return t == kFluid; });
}

// Hydrostatic density under the surface zs (rho0 at and above it).
template <class Eos>
WCF_HD inline float hydrostatic_density(const Eos& eos, float rho0, float g, float zs, float z) {
  const float head = zs - z;
  return eos.density(head > 0.f ? rho0 * g * head : 0.f);
}

// Extrapolated density of buffer particle a of zone k, unclamped (MdbcResult.mode: 2 first
// order, 1 Shepard, 0 no fluid neighbour -> hydrostatic from the imposed surface).
template <class Phys>
WCF_HD inline MdbcResult buffer_density_unclamped(std::uint32_t a, int k, const ObcState& s,
                                                  const ParticleView& P, const CellGridView& G,
                                                  const Phys& ph) {
  const double xa = P.x[a], za = P.z[a];
  const double xg = buffer_ghost_x(s.zone[k], xa);
  const MdbcSums sums = buffer_ghost_sums(xg, za, P, G, ph);
  const float fallback = hydrostatic_density(ph.eos, ph.rho0, ph.gravity,
                                             zone_surface(s, k, xa), static_cast<float>(za));
  return mdbc_extrapolate(sums, static_cast<float>(xa - xg), 0.f, s.det_min, fallback);
}

WCF_HD inline float clamp_density(float rho, float lo, float hi) {
  return rho < lo ? lo : (rho > hi ? hi : rho);
}

// Buffer particle state imposed before a force evaluation.
struct BufferImposed {
  float vx, vz, rho;
};

template <class Phys>
WCF_HD inline BufferImposed buffer_impose(std::uint32_t a, const ObcState& s,
                                          const ParticleView& P, const CellGridView& G,
                                          const Phys& ph) {
  const int k = zone_of_type(P.type[a]);
  BufferImposed r;
  r.vx = zone_velocity(s, k, P.x[a], P.z[a]);
  r.vz = 0.f;
  r.rho = clamp_density(buffer_density_unclamped(a, k, s, P, G, ph).rho, s.rho_min, s.rho_max);
  return r;
}

}  // namespace wcf
