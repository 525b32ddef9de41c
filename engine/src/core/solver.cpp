#include "core/solver.h"

#include <cstdio>
#include <stdexcept>

namespace wcf {

std::string Instability::describe() const {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "instability: %s: particle id %u (type %u) at x = %.6g m, z = %.6g m, "
                "v = (%.6g, %.6g) m/s, rho = %.6g kg/m^3; t = %.9g s, step %llu, dt = %.6g s",
                fault_name(fault), id, static_cast<unsigned>(type), x, z, vx, vz, rho, t,
                static_cast<unsigned long long>(step), dt);
  return buf;
}

void Solver::save(SolverState&) {
  throw std::runtime_error("restart is not supported by backend " + name());
}

void Solver::restore(const SolverState&) {
  throw std::runtime_error("restart is not supported by backend " + name());
}

void Solver::sample_probes(const std::vector<ProbeSpec>&, std::vector<double>&) {
  throw std::runtime_error("probes are not supported by backend " + name());
}

}  // namespace wcf
