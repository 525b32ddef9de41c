// Test-only: evaluate the per-particle physics of interaction.h on a particle set (host).
#pragma once

#include <vector>

#include "core/particles.h"
#include "core/run_config.h"
#include "neighbour/cell_list.h"
#include "physics/interaction.h"
#include "physics/physics_params.h"

namespace wcf::test {

// Holds a particle set, its EOS fields and a cell list; calls the gathers directly.
template <class Phys>
struct PhysicsFixture {
  Phys ph;
  ParticleSet ps;
  std::vector<float> p, c;
  CellList cells;

  PhysicsFixture(const RunConfig& cfg, const Phys& physics, ParticleSet particles)
      : ph(physics), ps(std::move(particles)) {
    cells.configure_support(cfg.domain_xmin, cfg.domain_xmax, cfg.domain_zmin, cfg.domain_zmax,
                            2.0 * cfg.h, 1);
    refresh();
  }
  void refresh() {
    cells.build(ps.x.data(), ps.z.data(), ps.size());
    p.resize(ps.size());
    c.resize(ps.size());
    for (std::size_t i = 0; i < ps.size(); ++i) {
      p[i] = ph.eos.pressure_from_dev(ps.rho_dev[i]);
      c[i] = ph.eos.sound_speed_from_dev(ps.rho_dev[i]);
    }
  }
  ParticleView view() const {
    return ParticleView{ps.type.data(), ps.x.data(), ps.z.data(), ps.vx.data(), ps.vz.data(),
                        ps.rho_dev.data(), p.data(),    c.data(),    ps.gx.data(), ps.gz.data()};
  }
  InteractionResult fluid(std::uint32_t a) const {
    return interact_fluid(a, view(), cells.view(), ph);
  }
  MdbcSums ghost_sums(std::uint32_t a) const {
    return mdbc_ghost_sums(a, view(), cells.view(), ph);
  }
};

template <class Eos, class Ddt>
Physics<Eos, Ddt, BoundaryKind::mdbc> physics_of(const RunConfig& c, const Eos& e, const Ddt& d) {
  return make_physics<Eos, Ddt, BoundaryKind::mdbc>(c, e, d);
}

}  // namespace wcf::test
