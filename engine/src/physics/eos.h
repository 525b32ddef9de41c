// Equations of state. Morris, paper Eq. (12): P = c0^2 (rho - rho0).
// Tait, paper Eq. (11) with a general exponent gamma (7 in the paper):
//   P = B [ (rho/rho0)^gamma - 1 ],  B = c0^2 rho0 / gamma.
// Speed of sound c = sqrt(dP/drho): Morris c = c0; Tait c = c0 (rho/rho0)^((gamma-1)/2).
// Each EOS also gives the hydrostatic density difference used by the Fourtakas density
// diffusion (Eq. 10), rho^H_ab = rho0 [ (1 + rho0 g z_ab / B)^(1/gamma) - 1 ], z_ab = z_a - z_b.
//
// The engine carries density as its deviation from rest, rho_dev = rho - rho0 (docs/engine.md,
// "Precision"): in float, rho itself resolves only 6e-5 kg/m^3 near 1000 (0.73 Pa at c0 = 109.6
// m/s), and that rounding, made at every step, drives a circulation in still water at
// dp = 0.02 m (docs/validation.md). rho_dev of a few kg/m^3 resolves ~1e-7. So the EOS takes
// and gives rho_dev; the Tait forms use expm1/log1p to keep that resolution.
#pragma once

#include <cmath>

#include "core/types.h"

namespace wcf {

struct EosMorris {
  // p and c of a neighbour cost a multiply (c: none) from its rho - rho0, which the pair loop has
  // loaded anyway, so interact_fluid computes them instead of loading the p and c arrays (8 bytes
  // fewer per neighbour; the same floats: pressure_from_dev is what filled p).
  static constexpr bool kCheapFromDev = true;
  float rho0 = 1000.f;
  float c0 = 1.f;
  float c02 = 1.f;
  float rho0_g_over_c02 = 0.f;  // rho0 g / c0^2 (hydrostatic density gradient)

  static EosMorris make(double rho0, double c0, double g) {
    EosMorris e;
    e.rho0 = static_cast<float>(rho0);
    e.c0 = static_cast<float>(c0);
    e.c02 = static_cast<float>(c0 * c0);
    e.rho0_g_over_c02 = static_cast<float>(rho0 * g / (c0 * c0));
    return e;
  }
  WCF_HD float pressure_from_dev(float rho_dev) const { return c02 * rho_dev; }  // Eq. (12)
  WCF_HD float dev_from_pressure(float p) const { return p / c02; }  // inverse of Eq. (12)
  WCF_HD float sound_speed_from_dev(float) const { return c0; }
  // gamma = 1, B = c0^2 rho0: rho^H_ab = rho0 g z_ab / c0^2 (exact, linear).
  WCF_HD float hydrostatic_density_difference(float z_ab) const { return rho0_g_over_c02 * z_ab; }
};

struct EosTait {
  static constexpr bool kCheapFromDev = false;  // expm1f / log1pf per neighbour: load p and c
  float rho0 = 1000.f;
  float c0 = 1.f;
  float gamma = 7.f;
  float inv_gamma = 1.f / 7.f;
  float half_gamma_m1 = 3.f;  // (gamma - 1) / 2
  float b = 1.f;              // B = c0^2 rho0 / gamma
  float rho0_g_over_b = 0.f;
  float k1 = 0.f, k2 = 0.f, k3 = 0.f;  // series of (1+x)^(1/gamma) - 1 = k1 x + k2 x^2 + k3 x^3

  static EosTait make(double rho0, double c0, double gamma, double g) {
    EosTait e;
    e.rho0 = static_cast<float>(rho0);
    e.c0 = static_cast<float>(c0);
    e.gamma = static_cast<float>(gamma);
    e.inv_gamma = static_cast<float>(1.0 / gamma);
    e.half_gamma_m1 = static_cast<float>(0.5 * (gamma - 1.0));
    const double b = c0 * c0 * rho0 / gamma;
    e.b = static_cast<float>(b);
    e.rho0_g_over_b = static_cast<float>(rho0 * g / b);
    const double n = 1.0 / gamma;
    e.k1 = static_cast<float>(n);
    e.k2 = static_cast<float>(n * (n - 1.0) / 2.0);
    e.k3 = static_cast<float>(n * (n - 1.0) * (n - 2.0) / 6.0);
    return e;
  }
  // Eq. (11): B [(1 + rho_dev/rho0)^gamma - 1] = B expm1(gamma log1p(rho_dev/rho0)).
  WCF_HD float pressure_from_dev(float rho_dev) const {
    return b * expm1f(gamma * log1pf(rho_dev / rho0));
  }
  // Inverse of Eq. (11): rho0 [(1 + p/B)^(1/gamma) - 1].
  WCF_HD float dev_from_pressure(float p) const { return rho0 * expm1f(inv_gamma * log1pf(p / b)); }
  WCF_HD float sound_speed_from_dev(float rho_dev) const {
    return c0 * expf(half_gamma_m1 * log1pf(rho_dev / rho0));
  }
  // Evaluated per pair, so powf is avoided: for |x| = |rho0 g z_ab / B| <= 0.02 (always the
  // case for z_ab <= 2h unless c0 is tiny) the cubic binomial series is exact to float
  // precision (remainder < 1e-8 relative to rho0); beyond, powf.
  WCF_HD float hydrostatic_density_difference(float z_ab) const {
    const float x = rho0_g_over_b * z_ab;
    if (x > -0.02f && x < 0.02f) return rho0 * x * (k1 + x * (k2 + x * k3));
    const float base = 1.f + x;
    return rho0 * (powf(base > 0.f ? base : 0.f, inv_gamma) - 1.f);
  }
};

}  // namespace wcf
