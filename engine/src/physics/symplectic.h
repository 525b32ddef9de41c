// Symplectic position-Verlet scheme (DualSPHysics), per particle.
// Predictor (forces F^n, D^n):
//   v^{n+1/2} = v^n + dt/2 F^n,  r^{n+1/2} = r^n + dt/2 v^n,  rho^{n+1/2} = rho^n + dt/2 D^n.
// Corrector (forces F^{n+1/2}, D^{n+1/2}):
//   v^{n+1} = v^n + dt F^{n+1/2},  r^{n+1} = r^n + dt (v^{n+1} + v^n)/2,
//   rho^{n+1} = rho^n (2 - eps)/(2 + eps),  eps = -(D^{n+1/2} / rho^{n+1/2}) dt.
// Fixed boundary particles do not move; under DBC their density follows the same density
// update (clamped to >= rho0 by the caller).
#pragma once

#include "core/types.h"

namespace wcf {

struct KinematicState {
  double x, z;
  float vx, vz, rho;
};

WCF_HD inline KinematicState symplectic_predictor(const KinematicState& s0, float ax, float az,
                                                  float drho, double dt) {
  const double half = 0.5 * dt;
  KinematicState s;
  s.x = s0.x + half * s0.vx;
  s.z = s0.z + half * s0.vz;
  s.vx = static_cast<float>(s0.vx + half * ax);
  s.vz = static_cast<float>(s0.vz + half * az);
  s.rho = static_cast<float>(s0.rho + half * drho);
  return s;
}

// `rho_half` is rho^{n+1/2} (the density at which D^{n+1/2} was evaluated).
WCF_HD inline KinematicState symplectic_corrector(const KinematicState& s0, float ax, float az,
                                                  float drho, float rho_half, double dt) {
  KinematicState s;
  s.vx = static_cast<float>(s0.vx + dt * ax);
  s.vz = static_cast<float>(s0.vz + dt * az);
  s.x = s0.x + 0.5 * dt * (static_cast<double>(s.vx) + s0.vx);
  s.z = s0.z + 0.5 * dt * (static_cast<double>(s.vz) + s0.vz);
  const double eps = -(static_cast<double>(drho) / rho_half) * dt;
  s.rho = static_cast<float>(s0.rho * (2.0 - eps) / (2.0 + eps));
  return s;
}

// Density-only versions for fixed DBC boundary particles.
WCF_HD inline float symplectic_predictor_rho(float rho0, float drho, double dt) {
  return static_cast<float>(rho0 + 0.5 * dt * drho);
}
WCF_HD inline float symplectic_corrector_rho(float rho0, float drho, float rho_half, double dt) {
  const double eps = -(static_cast<double>(drho) / rho_half) * dt;
  return static_cast<float>(rho0 * (2.0 - eps) / (2.0 + eps));
}

}  // namespace wcf
