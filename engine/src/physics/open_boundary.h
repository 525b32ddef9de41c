// Open inlet/outlet buffers (paper Sections 2.3 and 3.1; Tafuni et al. 2018; Verbrugge et
// al. 2019): per-particle functions for host and device. Backends only loop (docs/engine.md,
// "Open boundaries and damping").
//
// Geometry. A zone has an interface x_i, a width W = buffer_layers dp and a normal n pointing
// into the fluid: inlet n = +1 (buffer [x_i - W, x_i]), outlet n = -1 (buffer [x_i, x_i + W]).
// The depth of a point into the buffer is s = n (x_i - x): s < 0 fluid side, 0 <= s <= W in the
// buffer, s > W beyond its far side.
//
// Imposed quantities: horizontal velocity (inlet series of the innermost section / current
// profile, uniform in x: zone_velocity), vertical velocity vz = 0 (the paper, after Verbrugge
// et al. 2019: imposing the vertical orbital velocity gains nothing) or, at the inlet with
// inlet_w_continuity, w from continuity of the imposed u (inlet_profile.h inlet_w_continuity;
// docs/stability.md "Velocity noise at the inlet's interface"), surface height (buffer
// particles above it are inactive: outside the physics). Density: extrapolated from the fluid
// at the ghost node mirrored across the interface, x_g = 2 x_i - x, z_g = z, with the
// first-order corrected (Liu & Liu 2006) interpolation of mdbc.h:
//   rho_a = rho_g + (x_a - x_g) d rho/dx,
// Shepard where |det| < obc_det_min, hydrostatic from the imposed surface with no fluid
// neighbour; clamped to [rho_min, rho_max]. As everywhere in the engine the density is carried
// as rho_dev = rho - rho0 (eos.h).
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
  float dev_min, dev_max;  // [rho_min, rho_max] - rho0
  // Flather correction added to the imposed velocity of each zone, uniform over the depth
  // (physics/absorbing_boundary.h; 0 without absorption).
  float absorb_du[2] = {0.f, 0.f};
  // Inlet buffer vz: 0 (the paper's) or 1 (continuity of the imposed u: zone_vertical_velocity).
  int inlet_w_continuity = 0;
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
// Independent of x in both zones: at the inlet the series of the innermost section (the one
// next to the interface, largest x_sections) moves the whole buffer, so each row of buffer
// particles (fixed z, no forces) translates rigidly and stays a lattice of spacing dp with
// period W, in any flow direction; the refill at x - n W and the recycling at x + n W then land
// exactly on lattice sites. With the nearest section's velocity (the sections of the paper's
// Fig. 6) the rows were sheared at every section boundary under oscillating flow, irreversibly
// (particles crossing a boundary change velocity): after a few wave periods the rows had
// gaps and clumps, the fluid was pulled into the gaps next to the interface and the clumps
// entered the fluid (docs/stability.md, "Found by the soak"). The sections still set the
// surface (zone_surface), i.e. which buffer particles are active.
WCF_HD inline float zone_velocity(const ObcState& s, int k, double x, double z) {
  (void)x;
  if (k == 1) return profile_linear(s.current, static_cast<float>(z)) + s.absorb_du[1];
  return inlet_velocity(s.inlet, s.inlet.n_sections - 1, static_cast<float>(z)) + s.absorb_du[0];
}

// Vertical velocity imposed on a buffer particle of zone k at height z (file comment). Active
// particles carry it and are moved by it (the integrator); inactive ones, above the surface, are
// moved by it too (the backends' inactive advance), so every particle of the buffer follows the
// same vertical motion z(t) and the rows stay rows. With the inactive particles left at their
// heights, each row that the moving surface deactivated was frozen there and the next row came
// up onto it: on reactivation two particles stood almost on one another, the steep-wave ladder
// failed at the inlet's crest at dp 0.02 (docs/stability.md, "The inlet's inactive particles
// moved by w").
WCF_HD inline float zone_vertical_velocity(const ObcState& s, int k, double z) {
  if (k != 0 || !s.inlet_w_continuity) return 0.f;
  return inlet_w_continuity(s.inlet, static_cast<float>(z));
}

// Life-cycle decision of one particle between steps (docs/engine.md).
enum ObcAction : std::uint8_t {
  kObcKeep = 0,
  kObcToFluid,     // active buffer particle crossed into the fluid: becomes fluid; a new buffer
                   // particle is created at x - n W (the back of the buffer)
  kObcToBuffer,    // fluid entered a buffer below its surface: becomes buffer of that zone
                   // where its site is free, else removed (obc_site_of)
  kObcRemove,      // fluid entering above the surface: removed; active buffer particle beyond
                   // the far side: recycled to x + n W where that site is free, else removed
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

// The lattice rule (docs/engine.md "Life cycle"). A buffer holds at most one particle per
// lattice site: every life-cycle operation that puts a particle onto a buffer site is allowed
// only where no buffer particle of that zone lies within kObcRefillGap * dp of it:
//  - refill: an active buffer particle that crosses into the fluid (kObcToFluid) is replaced
//    one buffer width behind it, x - n W;
//  - entry: a fluid particle that enters a buffer below its surface (kObcToBuffer) becomes a
//    buffer particle where it is; on a taken site it is returned (obc_entry_return) where the
//    imposed flow at it enters the fluid, else removed (counted as mass out);
//  - recycling: an active buffer particle beyond the far side (kObcRemove of a buffer type)
//    is moved one buffer width forward, x + n W (the site the receding lattice vacated next to
//    the interface), where the flow there leaves the fluid; elsewhere, or on a taken site, it
//    is removed.
// On a steady inflow the refill site is a lattice gap (its nearest neighbour is dp away) and
// is always filled, and nothing enters or recycles. Under reversing flow (waves at the inlet)
// the rule keeps the buffer at its lattice density: without it, fluid that entered the buffer
// on the wave's backward phase kept its position on top of the receding lattice (buffer
// particles feel no force and keep z), the buffer next to the interface grew to several
// particles per site, and on the forward phase these clumps entered the fluid with a normal
// (extrapolated) density, i.e. too much mass for their pressure: the column at the interface
// sank through the bed (docs/stability.md, "Found by the soak"). Removing the lattice's own
// particles at the far side instead of recycling them left the front of the buffer short of
// particles after each backward phase, and the fluid was pulled into the gap.
constexpr double kObcRefillGap = 0.75;

WCF_HD inline bool obc_site_taken(double dx, double dz, double r) { return dx * dx + dz * dz < r * r; }

// The buffer site that decision d of an active particle of type t at (x, z) would fill, if
// any (the lattice rule above): returns false when the decision fills none.
WCF_HD inline bool obc_site_of(const ObcState& s, std::uint8_t t, const ObcDecision& d, double x,
                               double z, double& xs, double& zs) {
  const BufferZone& b = s.zone[d.zone];
  zs = z;
  if (d.action == kObcToFluid) {
    xs = x - b.normal * b.width;  // refill at the back
    return true;
  }
  if (d.action == kObcToBuffer) {
    xs = x;  // entry where it is
    return true;
  }
  if (d.action == kObcRemove && t != kFluid) {
    xs = x + b.normal * b.width;  // recycling to the front, only where the flow there leaves
    // the fluid (n u < 0). With a velocity uniform in x that is the flow that carried it past
    // the far side; the test matters if the velocity depends on x: a particle recycled into an
    // entering flow would cross into the fluid at once while its refill left the far side again
    // (a particle source, seen with per-section velocities at a flow reversal)
    return b.normal * zone_velocity(s, d.zone, xs, zs) < 0.0;
  }
  return false;
}

// A fluid particle that entered a buffer onto a taken site (it would sit on a buffer particle):
// where the imposed flow at it enters the fluid (n u > 0), its crossing is not outflow (noise of
// the particle positions at the interface, the free surface moving over it) and it is returned
// across the interface, mirrored (x -> 2 x_iface - x) with the imposed velocity, staying fluid;
// where the flow leaves the fluid it is removed (mass out). Returns true where it is returned,
// with its new x and vx. Removing it everywhere (the first version of the lattice rule) made the
// interface a one-way valve: test 3 at dp 0.06 lost 43 kg/m of fluid in 10 s and 7 % of the
// focused crest; keeping it as buffer on the taken site, or as fluid inside the buffer, sank
// fluid through the bed next to the inlet (docs/stability.md, "The entry rule, varied").
WCF_HD inline bool obc_entry_return(const ObcState& s, int k, double x, double z, double& x_back,
                                    float& vx_back) {
  const float u = zone_velocity(s, k, x, z);
  if (!(s.zone[k].normal * u > 0.0)) return false;
  x_back = buffer_ghost_x(s.zone[k], x);
  vx_back = u;
  return true;
}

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

// Hydrostatic density deviation rho - rho0 under the surface zs (0 at and above it).
template <class Eos>
WCF_HD inline float hydrostatic_density_dev(const Eos& eos, float rho0, float g, float zs, float z) {
  const float head = zs - z;
  return eos.dev_from_pressure(head > 0.f ? rho0 * g * head : 0.f);
}

// Extrapolated density of buffer particle a of zone k from the Liu-Liu sums at its ghost node
// (buffer_ghost_x(x_a), z_a), unclamped (MdbcResult.mode: 2 first order, 1 Shepard, 0 no fluid
// neighbour -> hydrostatic from the imposed surface). The CUDA backend's split gather computes
// the sums over several threads and calls this.
template <class Phys>
WCF_HD inline MdbcResult buffer_density_from_sums(std::uint32_t a, int k, const ObcState& s,
                                                  const ParticleView& P, const Phys& ph,
                                                  const MdbcSums& sums) {
  const double xa = P.x[a], za = P.z[a];
  const double xg = buffer_ghost_x(s.zone[k], xa);
  const float fallback = hydrostatic_density_dev(ph.eos, ph.rho0, ph.gravity,
                                                 zone_surface(s, k, xa), static_cast<float>(za));
  return mdbc_extrapolate(sums, static_cast<float>(xa - xg), 0.f, s.det_min, fallback);
}

// The same with the sums gathered here (one thread).
template <class Phys>
WCF_HD inline MdbcResult buffer_density_unclamped(std::uint32_t a, int k, const ObcState& s,
                                                  const ParticleView& P, const CellGridView& G,
                                                  const Phys& ph) {
  const MdbcSums sums = buffer_ghost_sums(buffer_ghost_x(s.zone[k], P.x[a]), P.z[a], P, G, ph);
  return buffer_density_from_sums(a, k, s, P, ph, sums);
}

WCF_HD inline float clamp_density(float dev, float lo, float hi) {
  return dev < lo ? lo : (dev > hi ? hi : dev);
}

// Buffer particle state imposed before a force evaluation.
struct BufferImposed {
  float vx, vz, rho_dev;
};

// From the ghost-node sums of particle a (buffer_density_from_sums).
template <class Phys>
WCF_HD inline BufferImposed buffer_impose_from_sums(std::uint32_t a, const ObcState& s,
                                                    const ParticleView& P, const Phys& ph,
                                                    const MdbcSums& sums) {
  const int k = zone_of_type(P.type[a]);
  BufferImposed r;
  r.vx = zone_velocity(s, k, P.x[a], P.z[a]);
  r.vz = zone_vertical_velocity(s, k, P.z[a]);
  r.rho_dev = clamp_density(buffer_density_from_sums(a, k, s, P, ph, sums).rho_dev, s.dev_min, s.dev_max);
  return r;
}

template <class Phys>
WCF_HD inline BufferImposed buffer_impose(std::uint32_t a, const ObcState& s,
                                          const ParticleView& P, const CellGridView& G,
                                          const Phys& ph) {
  const int k = zone_of_type(P.type[a]);
  return buffer_impose_from_sums(
      a, s, P, ph, buffer_ghost_sums(buffer_ghost_x(s.zone[k], P.x[a]), P.z[a], P, G, ph));
}

}  // namespace wcf
