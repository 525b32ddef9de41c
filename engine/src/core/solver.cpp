#include "core/solver.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "core/run_config.h"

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

void check_restorable(const SolverState& s, bool open_boundaries) {
  auto fail = [](const std::string& what) { throw InputError("restart state: " + what); };
  if (!(std::isfinite(s.t) && s.t >= 0)) fail("time " + std::to_string(s.t) + " is not finite and >= 0");
  if (s.active.size() == 0) fail("no particles");
  if (s.active.size() >= 0xffffffffull) fail("too many particles for 32-bit indices");
  if (!open_boundaries && s.inactive.size() != 0)
    fail(std::to_string(s.inactive.size()) +
         " inactive buffer particles, but this case has open_boundaries = off");
  std::uint64_t max_id = 0;
  for (std::size_t i = 0; i < s.active.size(); ++i) {
    if (s.active.type[i] >= kNumTypes)
      fail("particle " + std::to_string(i) + " has type " + std::to_string(s.active.type[i]));
    max_id = std::max<std::uint64_t>(max_id, s.active.id[i]);
  }
  for (std::size_t i = 0; i < s.inactive.size(); ++i) {
    if (!is_buffer(s.inactive.type[i]))
      fail("inactive particle " + std::to_string(i) + " has type " +
           std::to_string(s.inactive.type[i]) + " (expected 2 or 3)");
    max_id = std::max<std::uint64_t>(max_id, s.inactive.id[i]);
  }
  if (open_boundaries && s.next_id <= max_id)
    fail("next id " + std::to_string(s.next_id) + " is not above the largest id " +
         std::to_string(max_id));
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
