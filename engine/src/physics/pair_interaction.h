// Pair terms of the governing equations, for one pair (a, b) within the kernel support.
// r_ab = r_a - r_b (float offset computed from double positions), grad_a W_ab = F r_ab.
#pragma once

#include "core/types.h"
#include "physics/viscosity.h"

namespace wcf {

// Eq. (5): the pair's contribution to dv_a/dt is  -coef * r_ab  with
//   coef = m_b ( (P_a + P_b)/(rho_a rho_b) + Pi_ab ) F.
WCF_HD inline float momentum_pair_coef(float m_b, float p_a, float p_b, float rho_a, float rho_b,
                                       float pi_ab, float grad_f) {
  return m_b * ((p_a + p_b) / (rho_a * rho_b) + pi_ab) * grad_f;
}

// Eq. (8) without the factor rho_a: (m_b / rho_b) v_ab . grad_a W_ab = V_b (v_ab . r_ab) F.
WCF_HD inline float continuity_pair(float vol_b, float vr, float grad_f) {
  return vol_b * vr * grad_f;
}

}  // namespace wcf
