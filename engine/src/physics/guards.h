// Instability detection, per particle (docs/engine.md): NaN/Inf in position, velocity or
// density; density of a fluid-like particle outside [rho_min, rho_max]; a fluid-like particle
// outside the domain box. The dt-collapse test (dt below kDtCollapseFraction * CFL h / c0)
// is done by the solver on the whole step.
#pragma once

#include <cmath>

#include "core/run_config.h"
#include "core/types.h"

namespace wcf {

constexpr double kDtCollapseFraction = 1e-3;

enum class Fault : int { none = 0, not_finite = 1, density_range = 2, left_domain = 3, dt_collapse = 4 };

inline const char* fault_name(Fault f) {
  switch (f) {
    case Fault::none: return "none";
    case Fault::not_finite: return "non-finite position, velocity or density (NaN/Inf)";
    case Fault::density_range: return "density outside [rho_min, rho_max]";
    case Fault::left_domain: return "particle left the domain box";
    case Fault::dt_collapse: return "time step collapsed";
  }
  return "?";
}

struct GuardLimits {
  double xmin, xmax, zmin, zmax;
  float dev_min, dev_max;  // [rho_min, rho_max] - rho0: the density is carried as rho - rho0
};

// The limits of run.conf (domain box, rho_min/rho_max as deviations from rho0), host side.
inline GuardLimits guard_limits(const RunConfig& c) {
  return GuardLimits{c.domain_xmin, c.domain_xmax, c.domain_zmin, c.domain_zmax,
                     static_cast<float>(c.rho_min - c.rho0), static_cast<float>(c.rho_max - c.rho0)};
}

// Finite test that works on host and device (x - x is NaN for NaN and +-Inf).
WCF_HD inline bool finite_value(double v) { return v - v == 0.0; }

WCF_HD inline Fault check_particle(const GuardLimits& g, std::uint8_t type, double x, double z,
                                   float vx, float vz, float rho_dev) {
  if (!(finite_value(x) && finite_value(z) && finite_value(vx) && finite_value(vz) &&
        finite_value(rho_dev)))
    return Fault::not_finite;
  if (is_fluid_like(type)) {
    if (rho_dev < g.dev_min || rho_dev > g.dev_max) return Fault::density_range;
    if (x < g.xmin || x > g.xmax || z < g.zmin || z > g.zmax) return Fault::left_domain;
  }
  return Fault::none;
}

}  // namespace wcf
