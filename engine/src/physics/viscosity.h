// Artificial viscosity (Monaghan 1992), paper Eq. (6):
//   Pi_ab = -alpha c_ab mu_ab / rho_ab   if v_ab . r_ab < 0, else 0,
//   mu_ab = h v_ab . r_ab / (r_ab^2 + eta^2),  eta^2 = 0.01 h^2,
//   c_ab = (c_a + c_b)/2,  rho_ab = (rho_a + rho_b)/2.
#pragma once

#include "core/types.h"

namespace wcf {

struct ArtificialViscosity {
  float alpha = 0.f;
  float h = 0.f;
  float eta2 = 0.f;  // 0.01 h^2

  static ArtificialViscosity make(double alpha, double h) {
    ArtificialViscosity v;
    v.alpha = static_cast<float>(alpha);
    v.h = static_cast<float>(h);
    v.eta2 = static_cast<float>(0.01 * h * h);
    return v;
  }

  // mu_ab of Eq. (6); also the quantity the CFL condition bounds (timestep.h).
  WCF_HD float mu(float vr, float r2) const { return h * vr / (r2 + eta2); }

  // Pi_ab of Eq. (6), given mu_ab and v_ab . r_ab.
  WCF_HD float pi(float vr, float mu_ab, float c_a, float c_b, float rho_a, float rho_b) const {
    if (vr >= 0.f) return 0.f;
    const float c_ab = 0.5f * (c_a + c_b);
    const float rho_ab = 0.5f * (rho_a + rho_b);
    return -alpha * c_ab * mu_ab / rho_ab;
  }
};

}  // namespace wcf
