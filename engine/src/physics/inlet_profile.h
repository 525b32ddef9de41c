// Imposed horizontal velocity profiles of the open boundaries (host and device).
//
// Inlet (paper Section 3.1, Fig. 6; docs/formats.md section 4): at each vertical section of
// the inlet buffer the series gives the surface height zs and the horizontal velocity at
// n_heights heights; at one instant the velocity over the section is
//   1 height : constant,
//   2 heights: the straight line through both (extrapolated),
//   3 heights: the exact parabola through the three points (extrapolated outside [z1, z3]),
//   >= 4     : piecewise linear, held constant below the first and above the last height.
// A buffer particle takes the section nearest to its x. Time interpolation between the file
// rows is done once per evaluation (inlet_frame_at below: InletSeries::frame_at on the host,
// a one-block kernel in the CUDA backend); the per-particle functions here read the resulting
// InletFrame (a plain struct that can be passed by value or by pointer to a device kernel).
//
// Outlet (docs/formats.md section 5): the current U_c(z), linear in z between table points,
// held constant below the first and above the last point (U(d) above the still surface).
#pragma once

#include <cstdint>

#include "core/types.h"

namespace wcf {

constexpr int kMaxInletSections = 16;
constexpr int kMaxInletHeights = 32;

// The inlet series at one instant (linear interpolation between rows already applied).
struct InletFrame {
  int n_sections = 1;
  int n_heights = 1;
  float x_sections[kMaxInletSections] = {0.f};  // x of each section relative to inlet_x (<= 0)
  float heights[kMaxInletHeights] = {0.f};      // engine frame, strictly increasing
  float zs[kMaxInletSections] = {0.f};          // surface height of each section, engine frame
  float u[kMaxInletSections * kMaxInletHeights] = {0.f};  // u[s * n_heights + j]
  // inlet.dat format 2: the theory surface averaged over the absorbing inlet's level strip
  // (the Flather target, physics/absorbing_boundary.h); has_strip = 0 for format 1
  int has_strip = 0;
  float zs_strip = 0.f;
  // the theory averaged over the outlet's strip where gencase wrote it (the outlet's Flather
  // target, open_boundary_setup.h outlet_target_level); has_outlet_strip = 0 otherwise
  int has_outlet_strip = 0;
  float zs_outlet_strip = 0.f;
};

// The exact parabola through (z[0], u[0]), (z[1], u[1]), (z[2], u[2]) evaluated at zq, in
// Lagrange form (the same polynomial as the 3x3 Vandermonde solve of DualSPHysics; distinct
// heights assumed), in double precision.
WCF_HD inline float parabola_through(const float* z, const float* u, float zq) {
  const double z0 = z[0], z1 = z[1], z2 = z[2], q = zq;
  const double l0 = (q - z1) * (q - z2) / ((z0 - z1) * (z0 - z2));
  const double l1 = (q - z0) * (q - z2) / ((z1 - z0) * (z1 - z2));
  const double l2 = (q - z0) * (q - z1) / ((z2 - z0) * (z2 - z1));
  return static_cast<float>(u[0] * l0 + u[1] * l1 + u[2] * l2);
}

// Velocity over one section from its nh samples (the rule of the file comment).
WCF_HD inline float section_profile(int nh, const float* heights, const float* u, float zq) {
  if (nh <= 1) return u[0];
  if (nh == 2) {
    const double s = (static_cast<double>(zq) - heights[0]) / (heights[1] - heights[0]);
    return static_cast<float>(u[0] + s * (u[1] - u[0]));
  }
  if (nh == 3) return parabola_through(heights, u, zq);
  if (zq <= heights[0]) return u[0];
  if (zq >= heights[nh - 1]) return u[nh - 1];
  int lo = 0, hi = nh - 1;  // heights[lo] <= zq < heights[hi]
  while (hi - lo > 1) {
    const int mid = (lo + hi) / 2;
    if (heights[mid] <= zq) lo = mid; else hi = mid;
  }
  const double s = (static_cast<double>(zq) - heights[lo]) / (heights[hi] - heights[lo]);
  return static_cast<float>(u[lo] + s * (u[hi] - u[lo]));
}

// Index of the section nearest to x_rel = x - inlet_x.
WCF_HD inline int nearest_section(const InletFrame& f, float x_rel) {
  int best = 0;
  float dbest = x_rel - f.x_sections[0];
  dbest = dbest < 0.f ? -dbest : dbest;
  for (int s = 1; s < f.n_sections; ++s) {
    float d = x_rel - f.x_sections[s];
    d = d < 0.f ? -d : d;
    if (d < dbest) {
      dbest = d;
      best = s;
    }
  }
  return best;
}

// Imposed horizontal velocity of section s at height z. Above the section's surface (only
// inactive buffer particles are there) the value at the surface is used.
WCF_HD inline float inlet_velocity(const InletFrame& f, int s, float z) {
  const float zq = z < f.zs[s] ? z : f.zs[s];
  return section_profile(f.n_heights, f.heights, f.u + s * f.n_heights, zq);
}

// Vertical velocity of the inlet buffer from continuity, du/dx + dw/dz = 0 with w = 0 at the
// bed (engine frame z = 0): w(z) = -int_0^z du/dx dz', du/dx the difference of the two innermost
// sections' profiles over their spacing (the derivative between them). Composite Simpson over
// 8 intervals: exact for the 1-3 height profiles below the sections' surfaces (polynomials of
// degree <= 2). One section: no x derivative, w = 0. (docs/engine.md "Open boundaries and
// damping": open_boundary.inlet_vertical_velocity = continuity.)
WCF_HD inline float inlet_w_continuity(const InletFrame& f, float z) {
  if (f.n_sections < 2 || !(z > 0.f)) return 0.f;
  const int s1 = f.n_sections - 1, s0 = f.n_sections - 2;
  const double dx = static_cast<double>(f.x_sections[s1]) - f.x_sections[s0];
  if (dx == 0.0) return 0.f;
  constexpr int kIntervals = 8;  // even
  const double hz = static_cast<double>(z) / kIntervals;
  double sum = 0.0;
  for (int j = 0; j <= kIntervals; ++j) {
    const float zj = static_cast<float>(j * hz);
    const double du = static_cast<double>(inlet_velocity(f, s1, zj)) - inlet_velocity(f, s0, zj);
    sum += (j == 0 || j == kIntervals ? 1.0 : (j % 2 ? 4.0 : 2.0)) * du;
  }
  return static_cast<float>(-(sum * hz / 3.0) / dx);
}

// ---- time interpolation of the inlet series (InletSeries::frame_at on the host and the CUDA
// backend's per-evaluation frame kernel both use these, so the rule is written once).

// The series as plain arrays (host vectors or device memory): n_rows times t[r] (strictly
// increasing), zs[r * n_sections + s], u[(r * n_sections + s) * n_heights + j].
struct InletSeriesView {
  int n_sections = 0, n_heights = 0, n_rows = 0;
  const double* x_sections = nullptr;  // relative to the inlet interface
  const double* heights = nullptr;     // engine frame
  const double* t = nullptr;
  const float* zs = nullptr;
  const float* u = nullptr;
  const float* zs_strip = nullptr;         // zs_strip[r], or nullptr (format 1)
  const float* zs_outlet_strip = nullptr;  // zs_outlet_strip[r], or nullptr (none written)
};

// Rows bracketing `time` and the weight of the later one: linear between rows, the first/last
// row held outside [t_0, t_{n-1}].
struct InletRowWeight {
  int r0 = 0, r1 = 0;
  double w = 0;
};

// Rows r1 - 1 and r1 (t[r1 - 1] <= time < t[r1]) and the weight of r1; no FMA on the device.
WCF_HD inline InletRowWeight inlet_rows_around(const double* t, int r1, double time) {
  InletRowWeight rw;
  rw.r1 = r1;
  rw.r0 = r1 - 1;
#if defined(__CUDA_ARCH__)
  rw.w = __ddiv_rn(__dsub_rn(time, t[rw.r0]), __dsub_rn(t[rw.r1], t[rw.r0]));
#else
  rw.w = (time - t[rw.r0]) / (t[rw.r1] - t[rw.r0]);
#endif
  return rw;
}

WCF_HD inline InletRowWeight inlet_row_weight(const double* t, int n_rows, double time) {
  InletRowWeight rw;
  if (time <= t[0]) return rw;
  if (time >= t[n_rows - 1]) {
    rw.r0 = rw.r1 = n_rows - 1;
    return rw;
  }
  int lo = 0, hi = n_rows;  // first row with t > time (std::upper_bound)
  while (lo < hi) {
    const int mid = (lo + hi) / 2;
    if (t[mid] <= time) lo = mid + 1; else hi = mid;
  }
  return inlet_rows_around(t, lo, time);
}

// The rows and weight of inlet_row_weight (the same bits), found from a hint by a short forward
// scan: `hint` is the r1 of an earlier time of the same run (the CUDA backend keeps the last
// one per evaluation time in its control block), so the answer is at or a few rows after it
// (one row per 4.5 ms of the series against a step of 0.1 ms); a hint that is not at or before
// the answer, or that is more than kInletRowScan rows short of it, falls back to the binary
// search. Saves the binary search's ~14 dependent loads (8,850 rows) per evaluation.
constexpr int kInletRowScan = 8;
WCF_HD inline InletRowWeight inlet_row_weight_from(const double* t, int n_rows, double time,
                                                   int hint) {
  if (hint >= 1 && hint < n_rows && time > t[0] && time < t[n_rows - 1] && t[hint - 1] <= time) {
    for (int r1 = hint; r1 < n_rows && r1 < hint + kInletRowScan; ++r1) {
      // the first row after time: std::upper_bound's, as the search
      if (t[r1] > time) return inlet_rows_around(t, r1, time);
    }
  }
  return inlet_row_weight(t, n_rows, time);
}

// (1 - w) a + w b in double, rounded to float; no FMA contraction on the device, so host and
// device give the same bits.
WCF_HD inline float inlet_lerp(float a, float b, double w) {
#if defined(__CUDA_ARCH__)
  return static_cast<float>(__dadd_rn(__dmul_rn(__dsub_rn(1.0, w), a), __dmul_rn(w, b)));
#else
  return static_cast<float>((1 - w) * a + w * b);
#endif
}

// The time-independent part of a frame: counts, section positions, heights.
WCF_HD inline void inlet_frame_header(const InletSeriesView& s, InletFrame& fr) {
  fr.n_sections = s.n_sections;
  fr.n_heights = s.n_heights;
  for (int i = 0; i < s.n_sections; ++i) fr.x_sections[i] = static_cast<float>(s.x_sections[i]);
  for (int j = 0; j < s.n_heights; ++j) fr.heights[j] = static_cast<float>(s.heights[j]);
  fr.has_strip = s.zs_strip != nullptr;
  fr.has_outlet_strip = s.zs_outlet_strip != nullptr;
}

// Number of time-dependent values of a frame: the surfaces, the velocities and, for format 2,
// the strip surfaces (the inlet's, then the outlet's where written).
WCF_HD inline int inlet_frame_n_values(const InletSeriesView& s) {
  return s.n_sections * (1 + s.n_heights) + (s.zs_strip != nullptr ? 1 : 0) +
         (s.zs_outlet_strip != nullptr ? 1 : 0);
}

// Value k of a frame, k in [0, inlet_frame_n_values): k < n_sections the surface zs[k], then
// the velocities u[k - n_sections], last the strip surfaces (one device thread per value).
WCF_HD inline void inlet_frame_value(const InletSeriesView& s, const InletRowWeight& rw, int k,
                                     InletFrame& fr) {
  const long long ns = s.n_sections, nh = s.n_heights, r0 = rw.r0, r1 = rw.r1;
  const long long extra = k - ns * (1 + nh);
  if (extra >= 0) {
    if (extra == 0 && s.zs_strip != nullptr)
      fr.zs_strip = inlet_lerp(s.zs_strip[r0], s.zs_strip[r1], rw.w);
    else
      fr.zs_outlet_strip = inlet_lerp(s.zs_outlet_strip[r0], s.zs_outlet_strip[r1], rw.w);
    return;
  }
  if (k < ns) {
    fr.zs[k] = inlet_lerp(s.zs[r0 * ns + k], s.zs[r1 * ns + k], rw.w);
    return;
  }
  const int q = k - s.n_sections;  // = section * nh + j
  fr.u[q] = inlet_lerp(s.u[r0 * ns * nh + q], s.u[r1 * ns * nh + q], rw.w);
}

// The whole frame at `time` (serial).
WCF_HD inline InletFrame inlet_frame_at(const InletSeriesView& s, double time) {
  InletFrame fr;
  inlet_frame_header(s, fr);
  const InletRowWeight rw = inlet_row_weight(s.t, s.n_rows, time);
  const int nv = inlet_frame_n_values(s);
  for (int k = 0; k < nv; ++k) inlet_frame_value(s, rw, k, fr);
  return fr;
}

// A table z -> u (the current profile), strictly increasing z. n = 0: zero everywhere.
struct ProfileTable {
  int n = 0;
  const float* z = nullptr;
  const float* u = nullptr;
};

// Linear interpolation in z, held constant outside [z_0, z_{n-1}] (formats.md section 5).
WCF_HD inline float profile_linear(const ProfileTable& t, float zq) {
  if (t.n <= 0) return 0.f;
  if (zq <= t.z[0]) return t.u[0];
  if (zq >= t.z[t.n - 1]) return t.u[t.n - 1];
  int lo = 0, hi = t.n - 1;
  while (hi - lo > 1) {
    const int mid = (lo + hi) / 2;
    if (t.z[mid] <= zq) lo = mid; else hi = mid;
  }
  const double s = (static_cast<double>(zq) - t.z[lo]) / (t.z[hi] - t.z[lo]);
  return static_cast<float>(t.u[lo] + s * (t.u[hi] - t.u[lo]));
}

}  // namespace wcf
