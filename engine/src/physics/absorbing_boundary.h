// Absorbing (Flather-type) open boundaries: per-step scalar physics for host and device
// (docs/engine.md, "Absorbing open boundaries"). The backends only loop: the level of a strip is
// a reduction of strip_weight over fluid particles; everything else is a handful of scalars
// per step.
//
// Flather (1976) radiation condition from the shallow-water characteristics: a long wave
// travelling out of the domain carries u' = +-sqrt(g/d) eta' (sign: its direction of travel).
// A buffer with inward normal n (+1 inlet, -1 outlet; physics/open_boundary.h) lets the
// outgoing part through by imposing
//   u = u_target - n sqrt(g/d) (eta - eta_target)
// i.e. outlet: u = U_c(z) + sqrt(g/d) (eta_out - eta_target), eta_target = outlet_level - d;
//      inlet : u = u_theory(z, t) - sqrt(g/d) (eta_in - eta_theory(t)).
// eta is measured in a strip of fluid next to the buffer and low-passed in time (below); the
// correction is uniform over the depth (a long wave's velocity is).
//
// Level of a strip. The strip is [x_iface, x_iface + n Ws] on the fluid side of the interface.
// Each fluid particle stands for an area dp^2 of the x-z plane, so the column height averaged
// over the strip with a weight w(x) (integral 1) is H = dp^2 sum_i w(x_i) (exact on average,
// no surface detection). The weight is a triangle (peak at the strip centre): unlike a top-hat
// count it changes continuously as a particle moves, and for a lattice of spacing dp with
// Ws / 2 a multiple of dp it sums to exactly 1 per row for any shift of the lattice (the
// triangle is the convolution of two boxes of width Ws / 2, each of which counts exactly
// Ws / (2 dp) sites), so columns crossing the strip edges do not show as level noise.
#pragma once

#include <cmath>

#include "core/types.h"

namespace wcf {

// Measuring strip next to a buffer: q = n (x - x_iface) in [0, width] on the fluid side.
struct AbsorbingStrip {
  double x_iface = 0;  // the buffer interface
  double normal = 1;   // +1 inlet (fluid at x > x_iface), -1 outlet
  double width = 1;    // Ws [m]
};

// Triangular weight [1/m] of a point at x (integral over x = 1; 0 outside the strip).
WCF_HD inline double strip_weight(const AbsorbingStrip& s, double x) {
  const double q = s.normal * (x - s.x_iface);
  if (!(q > 0.0) || !(q < s.width)) return 0.0;
  const double half = 0.5 * s.width;
  const double r = q < half ? q : s.width - q;  // distance to the nearer edge, in [0, Ws/2]
  return r / (half * half);
}

// Column height [m] from the weight sum of the fluid particles of a strip (file comment).
WCF_HD inline double strip_column_height(double weight_sum, double dp) {
  return weight_sum * dp * dp;
}

// Flather velocity: u_target - n sqrt(g/d) (eta - eta_target), n the buffer's inward normal.
WCF_HD inline double flather_correction(double normal, double gravity, double depth, double eta,
                                        double eta_target) {
  return -normal * sqrt(gravity / depth) * (eta - eta_target);
}

// First-order low pass y' = (x - y) / tau over a step dt, exact for x constant over the step
// (y + (x - y)(1 - exp(-dt/tau))); tau <= 0: no filter. A first-order lag never exceeds
// 90 degrees, so the lagged Flather condition stays passive (it never feeds energy in).
WCF_HD inline double low_pass(double y, double x, double dt, double tau) {
  if (!(tau > 0.0)) return x;
  return x + (y - x) * exp(-dt / tau);
}

}  // namespace wcf
