// Modified dynamic boundary condition (mDBC, English et al. 2022; paper Section 2.2).
// A boundary particle a has a ghost node g = r_a + (gx, gz) mirrored into the fluid. The
// density at g comes from the fluid neighbours b of g by the first-order corrected kernel
// interpolation (Liu & Liu 2006): with V_b = m_b / rho_b, d_b = r_b - r_g and
// grad W = grad_g W(r_g - r_b) = F (r_g - r_b),
//   [ sum V W      sum V dx W      sum V dz W    ] [rho_g   ]   [ sum V rho W    ]
//   [ sum V dWx    sum V dx dWx    sum V dz dWx  ] [drho/dx ] = [ sum V rho dWx  ]
//   [ sum V dWz    sum V dx dWz    sum V dz dWz  ] [drho/dz ]   [ sum V rho dWz  ]
// Then rho_a = rho_g + (r_a - r_g) . grad rho (linear extrapolation back to the particle).
// |det| < det_min: Shepard value sum V rho W / sum V W. No fluid neighbour: rho0.
// The result is clamped to >= rho0 (no suction from walls; as DualSPHysics) by the caller
// (mdbc_clamp) so the unclamped extrapolation can be tested.
// The interpolated field is rho_dev = rho - rho0 (eos.h): the system is linear and its first
// row reproduces constants, so interpolating rho_dev gives rho_g - rho0 without float round-off
// of rho ~ 1000 in the sums. V_b uses the full density.
#pragma once

#include <cmath>

#include "core/types.h"

namespace wcf {

struct MdbcSums {
  // Matrix A (row-major) and right-hand side b of the 3x3 system above.
  float a[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
  float b[3] = {0, 0, 0};
  int n = 0;  // fluid neighbours of the ghost node

  // Add fluid neighbour b: vol = m_b/rho_b, dev_b = rho_b - rho0, dx = x_b - x_g, dz = z_b - z_g,
  // w = W(|r_g - r_b|), gwx, gwz = grad_g W components (F (x_g - x_b), F (z_g - z_b)).
  WCF_HD void add(float vol, float dev_b, float dx, float dz, float w, float gwx, float gwz) {
    const float vw = vol * w, vgx = vol * gwx, vgz = vol * gwz;
    a[0] += vw;
    a[1] += dx * vw;
    a[2] += dz * vw;
    a[3] += vgx;
    a[4] += dx * vgx;
    a[5] += dz * vgx;
    a[6] += vgz;
    a[7] += dx * vgz;
    a[8] += dz * vgz;
    b[0] += dev_b * vw;
    b[1] += dev_b * vgx;
    b[2] += dev_b * vgz;
    ++n;
  }
};

// The twelve entries of MdbcSums (a[0..8], then b[0..2]), each the sum over the neighbours of
// factor * (vol * weight) as add() forms it. weight: 0 w, 1 gwx, 2 gwz; factor: -1 none (the
// entry is the sum of vol * weight), 0 dx, 1 dz, 2 dev_b. The CUDA backend's split ghost gather
// adds the entries one per thread from these (test: Mdbc.EntryMapReproducesAdd).
constexpr int kMdbcEntries = 12;
WCF_HD constexpr int mdbc_entry_weight(int k) { return k < 9 ? k / 3 : k - 9; }
WCF_HD constexpr int mdbc_entry_factor(int k) { return k >= 9 ? 2 : k % 3 - 1; }

struct MdbcResult {
  float rho_dev = 0.f;  // rho - rho0 at the particle
  int mode = 0;  // 0 no fluid neighbour, 1 Shepard fallback, 2 first-order corrected
};

// Density deviation at the boundary particle: (ox, oz) = r_a - r_g = -(gx, gz). Eq. of English
// et al. (2022); 3x3 solve by Cramer's rule in double precision. dev_fallback: the value where
// the ghost node has no fluid neighbour.
WCF_HD inline MdbcResult mdbc_extrapolate(const MdbcSums& s, float ox, float oz, float det_min,
                                          float dev_fallback) {
  MdbcResult r;
  if (s.n == 0 || !(s.a[0] > 0.f)) {
    r.rho_dev = dev_fallback;
    r.mode = 0;
    return r;
  }
  const double a0 = s.a[0], a1 = s.a[1], a2 = s.a[2], a3 = s.a[3], a4 = s.a[4], a5 = s.a[5],
               a6 = s.a[6], a7 = s.a[7], a8 = s.a[8];
  const double det = a0 * (a4 * a8 - a5 * a7) - a1 * (a3 * a8 - a5 * a6) + a2 * (a3 * a7 - a4 * a6);
  if (fabs(det) < det_min) {
    r.rho_dev = s.b[0] / s.a[0];
    r.mode = 1;
    return r;
  }
  const double b0 = s.b[0], b1 = s.b[1], b2 = s.b[2];
  const double inv = 1.0 / det;
  // Cramer's rule: replace column k by b.
  const double rho_g = (b0 * (a4 * a8 - a5 * a7) - a1 * (b1 * a8 - a5 * b2) + a2 * (b1 * a7 - a4 * b2)) * inv;
  const double drdx = (a0 * (b1 * a8 - a5 * b2) - b0 * (a3 * a8 - a5 * a6) + a2 * (a3 * b2 - b1 * a6)) * inv;
  const double drdz = (a0 * (a4 * b2 - b1 * a7) - a1 * (a3 * b2 - b1 * a6) + b0 * (a3 * a7 - a4 * a6)) * inv;
  r.rho_dev = static_cast<float>(rho_g + ox * drdx + oz * drdz);
  r.mode = 2;
  return r;
}

// Boundary density is not allowed below rho0, rho_dev below 0 (prevents walls pulling fluid in).
WCF_HD inline float mdbc_clamp(float rho_dev) { return rho_dev < 0.f ? 0.f : rho_dev; }

}  // namespace wcf
