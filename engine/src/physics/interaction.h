// Per-particle gathers over the neighbours (host and device): each particle sums the pair
// terms of its neighbours; backends only loop over particles and store the results.
#pragma once

#include <cmath>
#include <cstdint>

#include "core/types.h"
#include "neighbour/cell_list.h"
#include "physics/density_diffusion.h"
#include "physics/mdbc.h"
#include "physics/pair_interaction.h"
#include "physics/physics_params.h"
#include "physics/wall_guard.h"

namespace wcf {

// What the force gathers read of a neighbour, packed (16-byte records: one vector load each).
struct alignas(16) NeighbourPos {
  double x, z;
};
struct alignas(16) NeighbourState {
  float vx, vz, rho_dev;
  std::uint32_t type;
};

// Raw SoA pointers to the state a force evaluation reads.
struct ParticleView {
  const std::uint8_t* type;
  const double* x;
  const double* z;
  const float* vx;  // fixed boundary particles carry v = 0
  const float* vz;
  const float* rho_dev;  // rho - rho0 (eos.h)
  const float* p;        // pressure from the EOS (computed before the gather)
  const float* c;  // speed of sound from the EOS (interact_fluid reads p and c of a neighbour
                   // only where the EOS is not cheap to evaluate: EosMorris::kCheapFromDev)
  const float* gx;
  const float* gz;
  // Optional packed copies of (x, z) and (vx, vz, rho_dev, type), slot by slot, for the force
  // gathers' neighbour loads (interact_fluid, interact_boundary_dbc): the CUDA backend packs
  // them before each gather (CudaOptions::packed); nullptr (the CPU): the SoA arrays above.
  // Same values either way, so the same arithmetic.
  const NeighbourPos* pos = nullptr;
  const NeighbourState* nb = nullptr;

  WCF_HD void position(std::uint32_t b, double& xb, double& zb) const {
    if (pos) {
      const NeighbourPos q = pos[b];
      xb = q.x;
      zb = q.z;
    } else {
      xb = x[b];
      zb = z[b];
    }
  }
  WCF_HD NeighbourState state(std::uint32_t b) const {
    if (nb) return nb[b];
    return NeighbourState{vx[b], vz[b], rho_dev[b], type[b]};
  }
};

// Slot i's packed records from the SoA arrays (the CUDA backend's pack before a force gather).
WCF_HD inline void pack_neighbour(const ParticleView& P, std::uint32_t i, NeighbourPos* pos,
                                  NeighbourState* nb) {
  pos[i] = NeighbourPos{P.x[i], P.z[i]};
  nb[i] = NeighbourState{P.vx[i], P.vz[i], P.rho_dev[i], P.type[i]};
}

struct InteractionResult {
  float ax = 0.f, az = 0.f;  // dv/dt (Eq. 5, gravity included)
  float drho = 0.f;          // drho/dt (Eq. 9)
  float mu_max = 0.f;        // max_b |mu_ab| (for the time step)
  std::uint32_t pairs = 0;   // neighbours within 2h
};

// Fluid-like particle a (types 0, 2, 3): momentum Eq. (5) with Eq. (6) (the pressures less the
// hydrostatic reference where the run has one, its gradient added exactly: hydrostatic_reference.h), continuity Eq. (9)
// with density diffusion Eq. (10) between fluid-like particles only. Boundary neighbours
// contribute pressure, viscosity (v_b = 0) and the continuity term; under mDBC, boundary
// neighbours closer than the guard radius also the wall guard (wall_guard.h), which pushes a
// particle that has got inside a wall back out. (The buffer particles' accelerations are not
// used: their motion is imposed.)
template <class Phys>
WCF_HD inline InteractionResult interact_fluid(std::uint32_t a, const ParticleView& P,
                                               const CellGridView& G, const Phys& ph) {
  const double xa = P.x[a], za = P.z[a];
  const float deva = P.rho_dev[a];
  const float vxa = P.vx[a], vza = P.vz[a], ca = P.c[a];
  const HydrostaticReference& pref = ph.pressure_reference;
  const float pa = P.p[a] - pref.pressure(static_cast<float>(za));  // P_a - P_ref,a
  const float support2 = ph.kernel.support2;
  float ax = 0.f, az = 0.f, dcont = 0.f, ddiff = 0.f, mu_max = 0.f;
  std::uint32_t pairs = 0;
  G.for_each_candidate(xa, za, [&](std::uint32_t b) {
    if (b == a) return;
    double xb, zb;
    P.position(b, xb, zb);
    const float dx = static_cast<float>(xa - xb);
    const float dz = static_cast<float>(za - zb);
    const float r2 = dx * dx + dz * dz;
    if (r2 >= support2) return;
    ++pairs;
    const NeighbourState nb = P.state(b);
    const std::uint8_t tb = static_cast<std::uint8_t>(nb.type);
    const float f = ph.kernel.grad_factor(sqrtf(r2));
    const float mb = ph.mass[tb];
    const float devb = nb.rho_dev, rhob = ph.rho0 + devb;
    const float vr = (vxa - nb.vx) * dx + (vza - nb.vz) * dz;  // v_ab . r_ab
    const float mu = ph.visc.mu(vr, r2);
    const float amu = mu < 0.f ? -mu : mu;
    mu_max = amu > mu_max ? amu : mu_max;
    const float rhoa = ph.rho0 + deva;
    float pb, cb;  // neighbour pressure and sound speed: from rho_b - rho0 where that is cheap
    if constexpr (Phys::Eos::kCheapFromDev) {
      pb = ph.eos.pressure_from_dev(devb);
      cb = ph.eos.sound_speed_from_dev(devb);
    } else {
      pb = P.p[b];
      cb = P.c[b];
    }
    if (pref.on()) pb -= pref.pressure(static_cast<float>(zb));
    const float pi = ph.visc.pi(vr, mu, ca, cb, rhoa, rhob) *
                     (is_fluid_like(tb) ? 1.f : ph.visc_boundary_factor);
    const float coef = momentum_pair_coef(mb, pa, pb, rhoa, rhob, pi, f);
    ax -= coef * dx;
    az -= coef * dz;
    const float volb = mb / rhob;
    dcont += continuity_pair(volb, vr, f);
    if (is_fluid_like(tb)) ddiff += ph.ddt.term(ph.eos, ca, deva, devb, dz, volb, f);
    if (Phys::boundary == BoundaryKind::mdbc && tb == kBoundary && r2 < ph.wall_guard_r2)
      wall_guard_accel(dx, dz, P.gx[b], P.gz[b], vxa, vza, ph.wall_guard, ax, az);  // rare
  });
  InteractionResult r;
  r.ax = ax;
  // the reference's exact gradient (hydrostatic_reference.h), then gravity
  r.az = az + pref.upward_gradient(static_cast<float>(za)) / (ph.rho0 + deva) - ph.gravity;
  r.drho = (ph.rho0 + deva) * dcont + ddiff;
  r.mu_max = mu_max;
  r.pairs = pairs;
  return r;
}

// DBC boundary particle a: continuity (Eq. 8) from its fluid-like neighbours, v_a = 0.
template <class Phys>
WCF_HD inline InteractionResult interact_boundary_dbc(std::uint32_t a, const ParticleView& P,
                                                      const CellGridView& G, const Phys& ph) {
  const double xa = P.x[a], za = P.z[a];
  const float rhoa = ph.rho0 + P.rho_dev[a];
  const float support2 = ph.kernel.support2;
  float dcont = 0.f;
  std::uint32_t pairs = 0;
  G.for_each_candidate(xa, za, [&](std::uint32_t b) {
    const std::uint8_t tb = P.type[b];  // (one byte: boundary candidates are skipped first)
    if (!is_fluid_like(tb)) return;
    double xb, zb;
    P.position(b, xb, zb);
    const float dx = static_cast<float>(xa - xb);
    const float dz = static_cast<float>(za - zb);
    const float r2 = dx * dx + dz * dz;
    if (r2 >= support2) return;
    const NeighbourState nb = P.state(b);
    ++pairs;
    const float f = ph.kernel.grad_factor(sqrtf(r2));
    const float vr = -(nb.vx * dx + nb.vz * dz);  // (0 - v_b) . r_ab
    dcont += continuity_pair(ph.mass[tb] / (ph.rho0 + nb.rho_dev), vr, f);
  });
  InteractionResult r;
  r.drho = rhoa * dcont;
  r.pairs = pairs;
  return r;
}

// The arguments of MdbcSums::add for one neighbour of a ghost node (dev = rho_b - rho0).
struct GhostTerm {
  float vol, dev, dx, dz, w, gwx, gwz;
};

// Term of candidate b at the ghost node (xg, zg); false when accept(type_b) fails or b lies
// beyond the support. The per-neighbour arithmetic of ghost_node_sums (the CUDA backend's
// split gather computes the terms in parallel and adds them in the same order).
template <class Phys, class Accept>
WCF_HD inline bool ghost_node_term(double xg, double zg, std::uint32_t b, const ParticleView& P,
                                   const Phys& ph, Accept accept, GhostTerm& t) {
  const std::uint8_t tb = P.type[b];
  if (!accept(tb)) return false;
  const float dx = static_cast<float>(xg - P.x[b]);  // x_g - x_b
  const float dz = static_cast<float>(zg - P.z[b]);
  const float r2 = dx * dx + dz * dz;
  if (r2 >= ph.kernel.support2) return false;
  const float r = sqrtf(r2);
  const float w = ph.kernel.w(r);
  const float f = ph.kernel.grad_factor(r);
  const float devb = P.rho_dev[b];
  t = GhostTerm{ph.mass[tb] / (ph.rho0 + devb), devb, -dx, -dz, w, f * dx, f * dz};
  return true;
}

WCF_HD inline void add_term(MdbcSums& s, const GhostTerm& t) {
  s.add(t.vol, t.dev, t.dx, t.dz, t.w, t.gwx, t.gwz);
}

// Liu-Liu sums (mdbc.h) at a ghost node (xg, zg) over the neighbours b with accept(type_b):
// the one gather behind both the mDBC boundary density and the open-boundary buffer density.
template <class Phys, class Accept>
WCF_HD inline MdbcSums ghost_node_sums(double xg, double zg, const ParticleView& P,
                                       const CellGridView& G, const Phys& ph, Accept accept) {
  MdbcSums s;
  G.for_each_candidate(xg, zg, [&](std::uint32_t b) {
    GhostTerm t;
    if (ghost_node_term(xg, zg, b, P, ph, accept, t)) add_term(s, t);
  });
  return s;
}

// mDBC sums at the ghost node of boundary particle a (fluid-like neighbours only).
template <class Phys>
WCF_HD inline MdbcSums mdbc_ghost_sums(std::uint32_t a, const ParticleView& P,
                                       const CellGridView& G, const Phys& ph) {
  return ghost_node_sums(P.x[a] + P.gx[a], P.z[a] + P.gz[a], P, G, ph,
                         [](std::uint8_t t) { return is_fluid_like(t); });
}

// mDBC density deviation rho - rho0 of boundary particle a from the sums s at its ghost node
// (clamped to >= 0): the step after the gather (shared with the CUDA backend's split gather).
template <class Phys>
WCF_HD inline float mdbc_density_from_sums(std::uint32_t a, const MdbcSums& s,
                                           const ParticleView& P, const Phys& ph) {
  const MdbcResult r = mdbc_extrapolate(s, -P.gx[a], -P.gz[a], ph.mdbc_det_min, 0.f);
  return mdbc_clamp(r.rho_dev);
}

// mDBC density deviation rho - rho0 of boundary particle a (clamped to >= 0).
template <class Phys>
WCF_HD inline float mdbc_boundary_density(std::uint32_t a, const ParticleView& P,
                                          const CellGridView& G, const Phys& ph) {
  return mdbc_density_from_sums(a, mdbc_ghost_sums(a, P, G, ph), P, ph);
}

}  // namespace wcf
