// The compile-time physics selection: one instantiation per (EOS, density diffusion, boundary)
// combination, chosen once at start by dispatch_physics(). A feature a case does not use
// (e.g. density diffusion = none) compiles to nothing in the interaction loop.
#pragma once

#include <cmath>
#include <type_traits>

#include "core/run_config.h"
#include "core/types.h"
#include "physics/density_diffusion.h"
#include "physics/eos.h"
#include "physics/kernel_wendland.h"
#include "physics/viscosity.h"
#include "physics/hydrostatic_reference.h"
#include "physics/wall_guard.h"

namespace wcf {

template <class EosT, class DdtT, BoundaryKind BK>
struct Physics {
  using Eos = EosT;
  using Ddt = DdtT;
  static constexpr BoundaryKind boundary = BK;

  WendlandKernel2D kernel;
  ArtificialViscosity visc;
  Eos eos;
  Ddt ddt;
  float mass[kNumTypes];  // particle mass by type
  float gravity;          // g, acting in -z
  float rho0;
  float mdbc_det_min;
  float visc_boundary_factor;  // multiplies Pi_ab for fluid-boundary pairs (0: free slip)
  float wall_guard;            // K = kappa c0^2 / dp^2 of wall_guard.h (0: off)
  float wall_guard_r2;         // (0.75 dp)^2: the guard's radius squared (0 when off)
  HydrostaticReference pressure_reference;  // P_ref of Eq. (5) (hydrostatic_reference.h; off: rho0_g 0)
};

template <class Eos, class Ddt, BoundaryKind BK>
Physics<Eos, Ddt, BK> make_physics(const RunConfig& c, const Eos& eos, const Ddt& ddt) {
  Physics<Eos, Ddt, BK> p;
  p.kernel = WendlandKernel2D::make(c.h);
  p.visc = ArtificialViscosity::make(c.visc_alpha, c.h);
  p.eos = eos;
  p.ddt = ddt;
  p.mass[kFluid] = static_cast<float>(c.mass_fluid);
  p.mass[kBoundary] = static_cast<float>(c.mass_boundary);
  p.mass[kInlet] = static_cast<float>(c.mass_fluid);
  p.mass[kOutlet] = static_cast<float>(c.mass_fluid);
  p.gravity = static_cast<float>(c.gravity);
  p.rho0 = static_cast<float>(c.rho0);
  p.mdbc_det_min = static_cast<float>(c.mdbc_det_min);
  p.visc_boundary_factor = static_cast<float>(c.visc_boundary_factor);
  p.wall_guard = static_cast<float>(c.wall_guard * c.c0 * c.c0 / (c.dp * c.dp));
  p.wall_guard_r2 = c.wall_guard > 0 ? static_cast<float>(std::pow(kWallGuardRadius * c.dp, 2)) : 0.f;
  if (c.pressure_reference) {
    p.pressure_reference.top = static_cast<float>(c.pressure_reference_top);
    p.pressure_reference.blend = static_cast<float>(c.pressure_reference_blend);
    p.pressure_reference.rho0_g = static_cast<float>(c.rho0 * c.gravity);
  }
  return p;
}

// Calls f(physics) with the instantiation selected by the run configuration.
template <class F>
void dispatch_physics(const RunConfig& c, F&& f) {
  auto with_eos = [&](const auto& eos) {
    using Eos = std::decay_t<decltype(eos)>;
    auto with_ddt = [&](const auto& ddt) {
      using Ddt = std::decay_t<decltype(ddt)>;
      if (c.boundary == BoundaryKind::mdbc)
        f(make_physics<Eos, Ddt, BoundaryKind::mdbc>(c, eos, ddt));
      else
        f(make_physics<Eos, Ddt, BoundaryKind::dbc>(c, eos, ddt));
    };
    if (c.density_diffusion == DiffusionKind::fourtakas)
      with_ddt(FourtakasDiffusion::make(c.delta, c.h));
    else
      with_ddt(NoDensityDiffusion{});
  };
  if (c.eos == EosKind::morris)
    with_eos(EosMorris::make(c.rho0, c.c0, c.gravity));
  else
    with_eos(EosTait::make(c.rho0, c.c0, c.tait_gamma, c.gravity));
}

}  // namespace wcf
