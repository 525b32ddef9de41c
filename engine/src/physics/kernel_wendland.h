// Quintic Wendland kernel in 2-D, paper Eq. (3):
//   W(r, h) = alpha_D (1 - q/2)^4 (2q + 1),  0 <= q = r/h <= 2,  alpha_D = 7 / (4 pi h^2).
// Gradient: dW/dr = -(5 alpha_D / h) q (1 - q/2)^3, hence
//   grad_a W_ab = F(r) r_ab  with  F(r) = -5 alpha_D / h^2 (1 - q/2)^3   (r_ab = r_a - r_b),
// which is regular at r = 0 (no division by r).
#pragma once

#include "core/types.h"

namespace wcf {

struct WendlandKernel2D {
  float h = 0;
  float inv_h = 0;
  float alpha_d = 0;    // 7 / (4 pi h^2)
  float grad_coef = 0;  // -5 alpha_D / h^2
  float support2 = 0;   // (2h)^2

  static WendlandKernel2D make(double h) {
    constexpr double kPi = 3.14159265358979323846;
    WendlandKernel2D k;
    k.h = static_cast<float>(h);
    k.inv_h = static_cast<float>(1.0 / h);
    const double a = 7.0 / (4.0 * kPi * h * h);
    k.alpha_d = static_cast<float>(a);
    k.grad_coef = static_cast<float>(-5.0 * a / (h * h));
    k.support2 = static_cast<float>(4.0 * h * h);
    return k;
  }

  // W(r), Eq. (3); zero for r >= 2h.
  WCF_HD float w(float r) const {
    const float q = r * inv_h;
    if (q >= 2.f) return 0.f;
    const float t = 1.f - 0.5f * q;
    const float t2 = t * t;
    return alpha_d * t2 * t2 * (2.f * q + 1.f);
  }

  // F(r) with grad_a W_ab = F(r) (r_a - r_b); zero for r >= 2h.
  WCF_HD float grad_factor(float r) const {
    const float q = r * inv_h;
    if (q >= 2.f) return 0.f;
    const float t = 1.f - 0.5f * q;
    return grad_coef * t * t * t;
  }
};

}  // namespace wcf
