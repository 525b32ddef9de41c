// Symplectic position-Verlet scheme (DualSPHysics), per particle.
// Predictor (forces F^n, D^n):
//   v^{n+1/2} = v^n + dt/2 F^n,  r^{n+1/2} = r^n + dt/2 v^n,  rho^{n+1/2} = rho^n + dt/2 D^n.
// Corrector (forces F^{n+1/2}, D^{n+1/2}):
//   v^{n+1} = v^n + dt F^{n+1/2},  r^{n+1} = r^n + dt (v^{n+1} + v^n)/2,
//   rho^{n+1} = rho^n (2 - eps)/(2 + eps),  eps = -(D^{n+1/2} / rho^{n+1/2}) dt.
// Fixed boundary particles do not move; under DBC their density follows the same density
// update (clamped to >= rho0 by the caller).
// Density is carried as rho_dev = rho - rho0 (eos.h): the corrector's update is written as an
// increment, rho^{n+1} - rho^n = -rho^n 2 eps / (2 + eps), added to rho_dev^n.
#pragma once

#include "core/types.h"

namespace wcf {

struct KinematicState {
  double x, z;
  float vx, vz, rho_dev;  // rho_dev = rho - rho0
};

WCF_HD inline KinematicState symplectic_predictor(const KinematicState& s0, float ax, float az,
                                                  float drho, double dt) {
  const double half = 0.5 * dt;
  KinematicState s;
  s.x = s0.x + half * s0.vx;
  s.z = s0.z + half * s0.vz;
  s.vx = static_cast<float>(s0.vx + half * ax);
  s.vz = static_cast<float>(s0.vz + half * az);
  s.rho_dev = static_cast<float>(s0.rho_dev + half * drho);
  return s;
}

// rho^{n+1} - rho^n of the corrector, from rho^n = rho0 + dev0 and rho^{n+1/2} = rho0 + dev_half.
WCF_HD inline double symplectic_density_increment(float rho0, float dev0, float drho, float dev_half,
                                                  double dt) {
  const double eps = -(static_cast<double>(drho) / (static_cast<double>(rho0) + dev_half)) * dt;
  return -(static_cast<double>(rho0) + dev0) * 2.0 * eps / (2.0 + eps);
}

// `dev_half` is rho^{n+1/2} - rho0 (the density at which D^{n+1/2} was evaluated).
WCF_HD inline KinematicState symplectic_corrector(const KinematicState& s0, float ax, float az,
                                                  float drho, float rho0, float dev_half, double dt) {
  KinematicState s;
  s.vx = static_cast<float>(s0.vx + dt * ax);
  s.vz = static_cast<float>(s0.vz + dt * az);
  s.x = s0.x + 0.5 * dt * (static_cast<double>(s.vx) + s0.vx);
  s.z = s0.z + 0.5 * dt * (static_cast<double>(s.vz) + s0.vz);
  s.rho_dev = static_cast<float>(s0.rho_dev +
                                 symplectic_density_increment(rho0, s0.rho_dev, drho, dev_half, dt));
  return s;
}

// Density-only versions for fixed DBC boundary particles (dev0 = rho^n - rho0).
WCF_HD inline float symplectic_predictor_dev(float dev0, float drho, double dt) {
  return static_cast<float>(dev0 + 0.5 * dt * drho);
}
WCF_HD inline float symplectic_corrector_dev(float rho0, float dev0, float drho, float dev_half,
                                             double dt) {
  return static_cast<float>(dev0 + symplectic_density_increment(rho0, dev0, drho, dev_half, dt));
}

}  // namespace wcf
