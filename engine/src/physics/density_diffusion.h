// Density diffusion term of Fourtakas et al. (2019), paper Eqs. (9)-(10):
//   D_a = delta h c_a sum_b (m_b/rho_b) Psi_ab . grad_a W_ab,
//   Psi_ab = 2 (rho^T_ba - rho^H_ab) r_ba / |r_ab|^2,  rho^T_ba = rho_b - rho_a,
//   rho^H_ab = hydrostatic density difference (eos.h), z_ab = z_a - z_b.
// Sign: the paper prints r_ab in Psi; with grad_a W_ab = F r_ab and F < 0 that term would be
// anti-diffusive. The diffusive form (Molteni & Colagrossi 2009, Antuono et al. 2010) uses
// r_ba = r_b - r_a, so Psi_ab . grad_a W_ab = -2 (rho_b - rho_a - rho^H_ab) F, which makes a
// density bump decay (tested). With grad W = F r the |r|^2 cancels exactly (no eta needed).
// Applied between fluid-like particles only (types 0, 2, 3; DualSPHysics' Fourtakas mode).
// rho_b - rho_a is formed from the deviations rho_dev = rho - rho0 (eos.h), exact in float.
#pragma once

#include "core/types.h"

namespace wcf {

struct NoDensityDiffusion {
  template <class Eos>
  WCF_HD float term(const Eos&, float, float, float, float, float, float) const {
    return 0.f;
  }
};

struct FourtakasDiffusion {
  float delta_h = 0.f;  // delta * h

  static FourtakasDiffusion make(double delta, double h) {
    FourtakasDiffusion d;
    d.delta_h = static_cast<float>(delta * h);
    return d;
  }

  // One pair's contribution to D_a (Eq. 9, second sum): needs c_a, dev_a = rho_a - rho0, dev_b,
  // z_ab = z_a - z_b, V_b = m_b/rho_b and the kernel gradient factor F.
  template <class Eos>
  WCF_HD float term(const Eos& eos, float c_a, float dev_a, float dev_b, float z_ab, float vol_b,
                    float grad_f) const {
    const float rho_h = eos.hydrostatic_density_difference(z_ab);
    const float psi_dot_grad = -2.f * (dev_b - dev_a - rho_h) * grad_f;
    return delta_h * c_a * vol_b * psi_dot_grad;
  }
};

}  // namespace wcf
