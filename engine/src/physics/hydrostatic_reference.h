// Hydrostatic pressure reference: the still water's hydrostatic pressure taken out of the
// momentum equation's pair sum and put back as its exact gradient. Not in the paper
// (docs/engine.md, "Equations"; measured in docs/validation.md §4, "The hydrostatic pressure reference").
//
// Why: Eq. (5)'s pressure term, -sum_b m_b (P_a + P_b)/(rho_a rho_b) grad_a W_ab, is the pressure
// gradient plus 2 (P_a/rho_a) grad C_a (C the kernel sum of the particle volumes): an error that
// vanishes on a perfect lattice and scales with the pressure itself. Under a sheared current the
// lattice rows slide over each other and over the bed's particles, grad C oscillates, and with
// the hydrostatic pressure (rho0 g d = 14.7 kPa at the bed of the paper's 1.5 m flume) that
// error pushes the first rows off their places and the layers above into bands (a near-bed
// excess and a mid-depth deficit of 20-30 mm/s at dp 0.05, whatever dp, c0 or alpha). With a
// reference pressure P_ref(z) of the still water,
//   dv_a/dt = -sum_b m_b ((P_a - P_ref,a) + (P_b - P_ref,b))/(rho_a rho_b) grad_a W_ab
//             - (dP_ref/dz)(z_a) / rho_a e_z + Pi terms + g,
// which is Eq. (5) again in the continuum (the reference's gradient exact instead of summed), but
// the lattice error now scales with P - P_ref, the dynamic pressure, not with the depth.
//
// P_ref must be zero wherever a kernel reaches the free surface: there the truncated sum is what
// gives P = 0 at the surface, and a reference would put P = P_ref above it instead. So it is the
// still water's hydrostatic pressure below a level `top` (below the lowest trough by 2h, chosen
// by gencase), joined to zero above it by a quadratic over `blend` (so that it and its gradient
// are continuous: a kink would be smoothed by the sum but not by the exact gradient):
//   s = top - z;   P_ref = rho0 g (s - blend/2)   for s >= blend,
//                  P_ref = rho0 g s^2 / (2 blend)  for 0 < s < blend,   P_ref = 0 for s <= 0.
// Below `top - blend` it is the still water's rho0 g (d - z) less a constant, rho0 g (d - top +
// blend/2): what is left of P there is that constant (the pressure a few h below the surface,
// which the top rows carry anyway) plus the dynamic part. Measured on test 5a at dp 0.05: the
// near-bed excess over 4-8 s falls from +19 to +8 mm/s and the mid-depth band (-27) goes.
#pragma once

#include "core/types.h"

namespace wcf {

struct HydrostaticReference {
  float top = 0.f;     // z above which P_ref = 0 [m, engine frame]
  float blend = 1.f;   // height of the quadratic join below `top` [m], > 0
  float rho0_g = 0.f;  // rho0 g [Pa/m]; 0: no reference (P_ref = 0 everywhere)

  WCF_HD bool on() const { return rho0_g != 0.f; }

  // P_ref(z) [Pa].
  WCF_HD float pressure(float z) const {
    const float s = top - z;
    if (!(s > 0.f) || rho0_g == 0.f) return 0.f;
    return rho0_g * (s >= blend ? s - 0.5f * blend : s * s / (2.f * blend));
  }

  // -dP_ref/dz (z) [Pa/m], >= 0: the reference's exact gradient, as an upward force per volume.
  WCF_HD float upward_gradient(float z) const {
    const float s = top - z;
    if (!(s > 0.f) || rho0_g == 0.f) return 0.f;
    return rho0_g * (s >= blend ? 1.f : s / blend);
  }
};

}  // namespace wcf
