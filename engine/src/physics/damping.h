// Damping zone, paper Section 3.3, Eqs. (31)-(32) (DualSPHysics form):
//   v = v0 f(x, dt),  f = 1 - dt * beta * ((x - x0) / (x1 - x0))^2,
// for fluid particles with x > x0, after each step (dt the step just taken). The ratio is
// clamped to 1 beyond x1 and f to >= 0 (as DualSPHysics: max(0, ...)), so the factor never
// reverses a velocity. Components: both (waves alone) or the vertical only (with a current,
// so the current is not damped).
#pragma once

#include "core/types.h"

namespace wcf {

struct DampingZone {
  double x0 = 0, x1 = 1;  // start and end of the zone, x0 < x1
  float beta = 0;         // beta of Eq. (32) [1/s]
  bool damp_x = true;     // damp vx
  bool damp_z = true;     // damp vz
};

// Eq. (32) with the clamps of the file comment.
WCF_HD inline float damping_factor(const DampingZone& d, double x, double dt) {
  if (!(x > d.x0)) return 1.f;
  double s = (x - d.x0) / (d.x1 - d.x0);
  s = s < 1.0 ? s : 1.0;
  const double f = 1.0 - dt * d.beta * s * s;
  return static_cast<float>(f > 0.0 ? f : 0.0);
}

// Eq. (31) on the chosen components.
WCF_HD inline void apply_damping(const DampingZone& d, double x, double dt, float& vx, float& vz) {
  const float f = damping_factor(d, x, dt);
  if (d.damp_x) vx *= f;
  if (d.damp_z) vz *= f;
}

}  // namespace wcf
