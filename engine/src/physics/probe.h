// In-run probes (gauges sampled by the engine; docs/engine.md "Probes"): the same measurements
// as postproc's snapshot gauges (postproc/postproc/gauges.py, docs/postproc.md), so a probe and
// a gauge of a snapshot at the same time agree to round-off of the float kernel.
//
// Over the FLUID particles (type 0 only; buffers and walls are excluded, as in postproc) with the
// quintic Wendland kernel W of Eq. (3), support 2h:
// * kernel mass sum  sigma(r) = sum_b m_b W(|r - r_b|, h)   (Eq. 2 with A = 1: the SPH density);
// * velocity at r: first-order corrected kernel interpolation, the kernel-weighted linear fit
//       sum_b V_b W [1, d_b][1, d_b]^T (v0, h grad v) = sum_b V_b W [1, d_b] v_b,
//   d_b = (r_b - r) / h, V_b = m_b / (rho0 + rho_dev_b); v0 is reported. Exact for any linear field where
//   the neighbours span two dimensions. Where det(M / sum V W) < det_min (postproc's
//   LINEAR_FIT_DET_MIN = 1e-3) the Shepard average sum V v W / sum V W is used; no fluid
//   neighbour: NaN (mode 0);
// * surface of the vertical line at x: heights z_k = z_lo + k dz, z_lo the lowest fluid particle
//   with |x_b - x| < 2h, up to 2h above the highest one, dz = dz_over_dp * dp; from the first
//   z_k with sigma >= fraction * rho0 the surface is the first later z_k with sigma below it,
//   linearly interpolated between the two heights. NaN where no z_k is wet.
// Defaults (ProbeMethod) equal postproc's SurfaceMethod: fraction 0.52 (calibrated on the
// engine's still water, docs/postproc.md), dz = dp/8.
//
// Neighbours come from a cell list (CellGridView) over the arrays passed in; its cells must be
// >= 2h and built from the current positions.
#pragma once

#include <cmath>
#include <cstdint>

#include "core/particles.h"
#include "core/types.h"
#include "neighbour/cell_list.h"
#include "physics/kernel_wendland.h"

namespace wcf {

struct ProbeMethod {
  double fraction = 0.52;     // surface where sigma < fraction * rho0 (postproc CALIBRATED_FRACTION)
  double dz_over_dp = 0.125;  // vertical step of the surface scan (postproc SurfaceMethod)
  double det_min = 1e-3;      // linear-fit determinant floor (postproc LINEAR_FIT_DET_MIN)
};

// The particles a probe reads (host or device pointers; structure of arrays).
struct ProbeCloud {
  const std::uint8_t* type = nullptr;
  const double* x = nullptr;
  const double* z = nullptr;
  const float* vx = nullptr;
  const float* vz = nullptr;
  const float* rho_dev = nullptr;  // rho - rho0
  double mass = 0;                 // fluid particle mass m [kg/m]
  double rho0 = 0;
  CellGridView grid;
};

// The cloud of a host particle set (the CPU backend and the tests); grid: a cell list built from
// ps's current positions.
inline ProbeCloud probe_cloud(const ParticleSet& ps, double mass, double rho0,
                              const CellGridView& grid) {
  ProbeCloud c;
  c.type = ps.type.data();
  c.x = ps.x.data();
  c.z = ps.z.data();
  c.vx = ps.vx.data();
  c.vz = ps.vz.data();
  c.rho_dev = ps.rho_dev.data();
  c.mass = mass;
  c.rho0 = rho0;
  c.grid = grid;
  return c;
}

// sigma(x, z) = sum_b m_b W(|r - r_b|) over fluid particles b.
WCF_HD inline double probe_mass_sum(const ProbeCloud& c, const WendlandKernel2D& k, double x,
                                    double z) {
  double s = 0;
  const double r2max = 4.0 * static_cast<double>(k.h) * k.h;
  c.grid.for_each_candidate(x, z, [&](std::uint32_t b) {
    if (c.type[b] != kFluid) return;
    const double dx = c.x[b] - x, dz = c.z[b] - z;
    const double r2 = dx * dx + dz * dz;
    if (r2 < r2max) s += k.w(static_cast<float>(sqrt(r2)));
  });
  return c.mass * s;
}

struct ProbeVelocity {
  double u = NAN, w = NAN;
  int mode = 0;  // 0 no fluid neighbour (NaN), 1 Shepard, 2 first-order corrected
};

// Solve the symmetric 3x3 system m x = r (Cramer's rule); false when singular.
WCF_HD inline bool probe_solve3(const double m[9], const double r[3], double out[3]) {
  const double det = m[0] * (m[4] * m[8] - m[5] * m[7]) - m[1] * (m[3] * m[8] - m[5] * m[6]) +
                     m[2] * (m[3] * m[7] - m[4] * m[6]);
  if (det == 0.0) return false;
  const double inv = 1.0 / det;
  out[0] = (r[0] * (m[4] * m[8] - m[5] * m[7]) - m[1] * (r[1] * m[8] - m[5] * r[2]) +
            m[2] * (r[1] * m[7] - m[4] * r[2])) * inv;
  out[1] = (m[0] * (r[1] * m[8] - m[5] * r[2]) - r[0] * (m[3] * m[8] - m[5] * m[6]) +
            m[2] * (m[3] * r[2] - r[1] * m[6])) * inv;
  out[2] = (m[0] * (m[4] * r[2] - r[1] * m[7]) - m[1] * (m[3] * r[2] - r[1] * m[6]) +
            r[0] * (m[3] * m[7] - m[4] * m[6])) * inv;
  return true;
}

// Velocity (u, w) at (x, z) by the corrected interpolation of the header comment.
WCF_HD inline ProbeVelocity probe_velocity(const ProbeCloud& c, const WendlandKernel2D& k,
                                           double x, double z, double det_min) {
  double m[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
  double ru[3] = {0, 0, 0}, rw[3] = {0, 0, 0};
  const double h = k.h, inv_h = 1.0 / h, r2max = 4.0 * h * h;
  c.grid.for_each_candidate(x, z, [&](std::uint32_t b) {
    if (c.type[b] != kFluid) return;
    const double dx = c.x[b] - x, dz = c.z[b] - z;
    const double r2 = dx * dx + dz * dz;
    if (!(r2 < r2max)) return;
    const double vw = c.mass / (c.rho0 + c.rho_dev[b]) * k.w(static_cast<float>(sqrt(r2)));
    const double ex = dx * inv_h, ez = dz * inv_h;
    m[0] += vw;
    m[1] += vw * ex;
    m[2] += vw * ez;
    m[4] += vw * ex * ex;
    m[5] += vw * ex * ez;
    m[8] += vw * ez * ez;
    ru[0] += vw * c.vx[b];
    ru[1] += vw * ex * c.vx[b];
    ru[2] += vw * ez * c.vx[b];
    rw[0] += vw * c.vz[b];
    rw[1] += vw * ex * c.vz[b];
    rw[2] += vw * ez * c.vz[b];
  });
  m[3] = m[1];
  m[6] = m[2];
  m[7] = m[5];
  ProbeVelocity v;
  if (!(m[0] > 0)) return v;
  v.u = ru[0] / m[0];
  v.w = rw[0] / m[0];
  v.mode = 1;
  double n[9];
  for (int i = 0; i < 9; ++i) n[i] = m[i] / m[0];
  const double det = n[0] * (n[4] * n[8] - n[5] * n[7]) - n[1] * (n[3] * n[8] - n[5] * n[6]) +
                     n[2] * (n[3] * n[7] - n[4] * n[6]);
  double su[3], sw[3];
  if (fabs(det) >= det_min && probe_solve3(m, ru, su) && probe_solve3(m, rw, sw)) {
    v.u = su[0];
    v.w = sw[0];
    v.mode = 2;
  }
  return v;
}

// Lowest and highest fluid particle with |x_b - x| < 2h (the scanned column) among the grid
// rows [row0, row1); false if none. The extremes of row ranges combine exactly (min/max), which
// the CUDA probe kernel uses to split a column over the threads of a block.
WCF_HD inline bool probe_column_extent_rows(const ProbeCloud& c, double x, double two_h, int row0,
                                            int row1, double& zlo, double& zhi) {
  const CellGridView& g = c.grid;
  int cx, cz;
  g.cell_of(x, g.zmin, cx, cz);
  int x0, x1;
  g.stencil_columns(cx, x0, x1);
  bool any = false;
  for (int row = row0 < 0 ? 0 : row0; row < row1 && row < g.ncz; ++row) {
    const std::uint32_t begin = g.cell_start[row * g.ncx + x0];
    const std::uint32_t end = g.cell_start[row * g.ncx + x1 + 1];
    for (std::uint32_t s = begin; s < end; ++s) {
      const std::uint32_t b = g.slot(s);
      if (c.type[b] != kFluid || !(fabs(c.x[b] - x) < two_h)) continue;
      if (!any || c.z[b] < zlo) zlo = c.z[b];
      if (!any || c.z[b] > zhi) zhi = c.z[b];
      any = true;
    }
  }
  return any;
}

// The whole column (every grid row).
WCF_HD inline bool probe_column_extent(const ProbeCloud& c, double x, double two_h, double& zlo,
                                       double& zhi) {
  return probe_column_extent_rows(c, x, two_h, 0, c.grid.ncz, zlo, zhi);
}

// Number of scan heights z_k = zlo + k dz for the column extent [zlo, zhi] (zhi the highest
// fluid particle; the scan goes up to 2h above it), dz = dz_over_dp * dp.
WCF_HD inline int probe_scan_count(double zlo, double zhi, double two_h, double dz) {
  return static_cast<int>(ceil((zhi + two_h - zlo) / dz)) + 1;
}

// Height of the first down-crossing of `threshold` after the first wet height (linear
// interpolation between the two heights around it); NaN when never wet (or never dry again).
// sigma_at(z) evaluates the mass sum.
template <class SigmaAt>
WCF_HD double probe_first_downcrossing(double zlo, double dz, int nz, double threshold,
                                       SigmaAt&& sigma_at) {
  bool wet = false;
  double s_prev = 0;
  for (int k = 0; k < nz; ++k) {
    const double zk = zlo + dz * k;
    const double s = sigma_at(zk);
    if (!wet) {
      wet = s >= threshold;
    } else if (!(s >= threshold)) {
      const double f = (s_prev - threshold) / (s_prev - s);
      return zlo + dz * (k - 1) + f * dz;
    }
    s_prev = s;
  }
  return NAN;
}

// Surface height z_s(x) in the engine frame (eta = z_s - still_water_level); NaN where dry.
WCF_HD inline double probe_surface(const ProbeCloud& c, const WendlandKernel2D& k, double x,
                                   double dp, double rho0, const ProbeMethod& pm) {
  const double two_h = 2.0 * static_cast<double>(k.h);
  double zlo = 0, zhi = 0;
  if (!probe_column_extent(c, x, two_h, zlo, zhi)) return NAN;
  const double dz = pm.dz_over_dp * dp;
  const int nz = probe_scan_count(zlo, zhi, two_h, dz);
  return probe_first_downcrossing(zlo, dz, nz, pm.fraction * rho0,
                                  [&](double zk) { return probe_mass_sum(c, k, x, zk); });
}

}  // namespace wcf
