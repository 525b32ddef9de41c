// Variable time step (DualSPHysics form, docs/engine.md):
//   dt = CFL * min( dt_f, dt_cv ),
//   dt_f  = min_a sqrt( h / |f_a| )                        (f_a: total acceleration incl. g),
//   dt_cv = h / ( c_max + max_ab |mu_ab| ),  mu_ab = h v_ab.r_ab / (r_ab^2 + eta^2)  (Eq. 6),
// c_max the largest speed of sound among fluid-like particles (= c0 for Morris).
#pragma once

#include <cmath>

#include "core/types.h"

namespace wcf {

struct TimestepTerms {
  double acc_max = 0;  // max |f_a|
  double mu_max = 0;   // max |mu_ab|
  double c_max = 0;
};

// WCF_HD: the CUDA backend reduces the step on the device with this same function.
WCF_HD inline double cfl_timestep(double cfl, double h, const TimestepTerms& t) {
  const double dt_f = t.acc_max > 0 ? std::sqrt(h / t.acc_max) : INFINITY;
  const double dt_cv = h / (t.c_max + t.mu_max);
  return cfl * std::fmin(dt_f, dt_cv);
}

}  // namespace wcf
