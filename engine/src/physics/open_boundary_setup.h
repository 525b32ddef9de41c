// Open boundaries: the host-side set-up at t = 0 and the per-instant ObcState, written once for
// both backends (docs/engine.md, "Open boundaries and damping"; the per-particle functions are
// physics/open_boundary.h). The CUDA backend calls these at start; its device kernels build the
// same ObcState per evaluation with obc_state_fields() + inlet_frame_value().
//   - obc_state_fields(): every field of ObcState except the inlet frame;
//   - still_water_frame(): the inlet frame when inlet_file = none (vx = 0, zs = d);
//   - inlet_target_level(), outlet_target_level(): the absorbing zones' targets from a frame;
//   - obc_zones(), setup_open_boundary_particles(): zone geometry and checks, the lattice
//     column of each buffer completed to its highest surface + 2 dp, buffer particles at or
//     above the imposed surface moved to the inactive set (the CPU backend's set-up, as
//     solver_cpu.cpp does it).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "core/particles.h"
#include "core/run_config.h"
#include "core/types.h"
#include "io/inlet_series.h"
#include "physics/absorbing_boundary.h"
#include "physics/inlet_profile.h"
#include "physics/guards.h"
#include "physics/open_boundary.h"

namespace wcf {

// The scalar part of an ObcState (zones, outlet level, current table, limits, absorbing
// corrections, the inlet's vz rule); the inlet frame is filled by the caller.
WCF_HD inline void obc_state_fields(const BufferZone& inlet, const BufferZone& outlet,
                                    float outlet_level, const ProfileTable& current, float det_min,
                                    float dev_min, float dev_max, float du_inlet, float du_outlet,
                                    int inlet_w_continuity, ObcState& s) {
  s.zone[0] = inlet;
  s.zone[1] = outlet;
  s.outlet_level = outlet_level;
  s.current = current;
  s.det_min = det_min;
  s.dev_min = dev_min;
  s.dev_max = dev_max;
  s.absorb_du[0] = du_inlet;
  s.absorb_du[1] = du_outlet;
  s.inlet_w_continuity = inlet_w_continuity;
}

// inlet_file = none: still water imposed (one section, one height, u = 0, zs = d).
WCF_HD inline void still_water_frame(float still_water_level, InletFrame& f) {
  f.n_sections = 1;
  f.n_heights = 1;
  f.x_sections[0] = 0.f;
  f.zs[0] = still_water_level;
  f.u[0] = 0.f;
}

// eta_theory - d of a frame, the absorbing inlet's target: the theory averaged over its level
// strip (inlet.dat format 2), else the surface of the innermost section (largest x_sections).
WCF_HD inline double inlet_target_level(const InletFrame& f, double still_water_level) {
  if (f.has_strip) return static_cast<double>(f.zs_strip) - still_water_level;
  int inner = 0;
  for (int s = 1; s < f.n_sections; ++s)
    if (f.x_sections[s] > f.x_sections[inner]) inner = s;
  return static_cast<double>(f.zs[inner]) - still_water_level;
}

// eta_target of the absorbing outlet: the theory averaged over its strip where gencase wrote it
// (inlet.dat column zs_outlet_strip: a strip ahead of the damping zone sees the incident waves),
// else `still_target` = outlet_level - d (a strip next to the outlet, where the waves are damped).
WCF_HD inline double outlet_target_level(const InletFrame& f, double still_water_level,
                                         double still_target) {
  if (f.has_outlet_strip) return static_cast<double>(f.zs_outlet_strip) - still_water_level;
  return still_target;
}

// The buffer zones of a configuration; throws InputError when W < 2h.
inline void obc_zones(const RunConfig& cfg, BufferZone zones[2]) {
  const double w = cfg.buffer_layers * cfg.dp;
  if (w < 2.0 * cfg.h * (1.0 - 1e-9))
    throw InputError("run.conf: buffer_layers = " + std::to_string(cfg.buffer_layers) +
                     ": buffer width buffer_layers*dp = " + std::to_string(w) +
                     " m is less than the kernel support 2h = " + std::to_string(2.0 * cfg.h) +
                     " m (the fluid next to a buffer needs full kernel support)");
  zones[0] = BufferZone{cfg.inlet_x, 1.0, w};
  zones[1] = BufferZone{cfg.outlet_x, -1.0, w};
}

// Host ObcState at time t (absorbing corrections du).
inline ObcState obc_state_host(const RunConfig& cfg, const BufferZone zones[2],
                               const OpenBoundaryInputs& in, double t, const double du[2]) {
  ObcState s;
  if (in.has_inlet)
    s.inlet = in.inlet.frame_at(t);
  else
    still_water_frame(static_cast<float>(cfg.still_water_level), s.inlet);
  const GuardLimits lim = guard_limits(cfg);
  obc_state_fields(zones[0], zones[1], static_cast<float>(cfg.outlet_level),
                   in.has_current ? in.current.table() : ProfileTable{},
                   static_cast<float>(cfg.obc_det_min), lim.dev_min, lim.dev_max,
                   static_cast<float>(du[0]), static_cast<float>(du[1]),
                   cfg.inlet_w_continuity ? 1 : 0, s);
  return s;
}

struct ObcSetup {
  BufferZone zones[2];
  ParticleSet inactive;       // buffer particles at or above the imposed surface at t = 0
  std::uint64_t created = 0;  // lattice sites filled at start
  std::uint64_t next_id = 0;  // max id + 1
};

// At start: zone geometry, checks, the full lattice column of each buffer up to its highest
// surface + 2 dp (missing sites created), buffer particles above the surface made inactive
// (removed from `ps`, in their order, into ObcSetup::inactive). Throws InputError.
template <class Eos>
ObcSetup setup_open_boundary_particles(const RunConfig& cfg, const OpenBoundaryInputs& in,
                                       const Eos& eos, float rho0, float gravity,
                                       ParticleSet& ps) {
  ObcSetup r;
  obc_zones(cfg, r.zones);
  const double dp = cfg.dp;
  const double w = r.zones[0].width;
  std::uint32_t max_id = 0;
  const double tol = 1e-6 * w;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    max_id = std::max(max_id, ps.id[i]);
    if (!is_buffer(ps.type[i])) continue;
    const BufferZone& b = r.zones[zone_of_type(ps.type[i])];
    const double s = buffer_depth(b, ps.x[i]);
    if (s < -tol || s > w + tol) {
      const double lo = std::min(b.x_iface, b.x_iface - b.normal * w);
      throw InputError("particle id " + std::to_string(ps.id[i]) + " (type " +
                       std::to_string(ps.type[i]) + ") at x = " + std::to_string(ps.x[i]) +
                       " lies outside its buffer [" + std::to_string(lo) + ", " +
                       std::to_string(lo + w) + "] (run.conf inlet_x/outlet_x, buffer_layers)");
    }
  }
  r.next_id = static_cast<std::uint64_t>(max_id) + 1;
  auto new_id = [&]() -> std::uint32_t {
    if (r.next_id > 0xffffffffull) throw InputError("particle ids exhausted (32 bits)");
    return static_cast<std::uint32_t>(r.next_id++);
  };
  const double du0[2] = {0.0, 0.0};
  const ObcState st = obc_state_host(cfg, r.zones, in, 0.0, du0);
  auto hydrostatic = [&](float zs, double z) {
    return hydrostatic_density_dev(eos, rho0, gravity, zs, static_cast<float>(z));
  };
  const int layers = cfg.buffer_layers;
  for (int k = 0; k < 2; ++k) {
    double ztop = k == 1 ? cfg.outlet_level : cfg.still_water_level;
    if (k == 0 && in.has_inlet) ztop = std::max(ztop, in.inlet.max_surface());
    ztop += 2.0 * dp;
    const int nrow = static_cast<int>(std::floor(ztop / dp - 0.5)) + 1;
    if (nrow <= 0) continue;
    std::vector<char> occupied(static_cast<std::size_t>(layers) * nrow, 0);
    const std::uint8_t t = type_of_zone(k);
    for (std::size_t i = 0; i < ps.size(); ++i) {
      if (ps.type[i] != t) continue;
      const double s = buffer_depth(r.zones[k], ps.x[i]) / dp - 0.5;
      const double q = ps.z[i] / dp - 0.5;
      const long kk = std::lround(s), j = std::lround(q);
      if (kk >= 0 && kk < layers && j >= 0 && j < nrow && std::fabs(s - kk) < 0.25 &&
          std::fabs(q - j) < 0.25)
        occupied[kk * nrow + j] = 1;
    }
    for (int kk = 0; kk < layers; ++kk)
      for (int j = 0; j < nrow; ++j) {
        if (occupied[kk * nrow + j]) continue;
        const double x = r.zones[k].x_iface - r.zones[k].normal * (kk + 0.5) * dp;
        const double z = (j + 0.5) * dp;
        ps.push_back(new_id(), t, x, z, zone_velocity(st, k, x, z), 0.f,
                     hydrostatic(zone_surface(st, k, x), z));
        ++r.created;
      }
  }
  std::size_t w_idx = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const std::uint8_t t = ps.type[i];
    if (is_buffer(t) && !(ps.z[i] < zone_surface(st, zone_of_type(t), ps.x[i]))) {
      r.inactive.append_from(ps, i);
      continue;
    }
    ps.copy_within(i, w_idx++);
  }
  ps.resize(w_idx);
  return r;
}

// Column heights of the absorbing strips over the fluid particles of `ps` (serial; the CPU
// backend's strip_heights).
inline void strip_heights_host(const ParticleSet& ps, const AbsorbingStrip strips[2], double dp,
                               double h[2]) {
  double w0 = 0, w1 = 0;
  for (std::size_t a = 0; a < ps.size(); ++a) {
    if (ps.type[a] != kFluid) continue;
    w0 += strip_weight(strips[0], ps.x[a]);
    w1 += strip_weight(strips[1], ps.x[a]);
  }
  h[0] = strip_column_height(w0, dp);
  h[1] = strip_column_height(w1, dp);
}

}  // namespace wcf
