// Structure-of-arrays particle state (the persistent fields of docs/formats.md, section 1).
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/types.h"

namespace wcf {

// The state that persists from step to step and is written to snapshots.
// Positions are double; all other fields float (formats.md). Density is carried as its
// deviation from rest, rho_dev = rho - rho0 (physics/eos.h: float rho ~ 1000 resolves only
// 6e-5 kg/m^3). Arrays can be resized between steps (open boundaries create and remove particles).
struct ParticleSet {
  std::vector<std::uint32_t> id;
  std::vector<std::uint8_t> type;
  std::vector<double> x, z;
  std::vector<float> vx, vz, rho_dev;  // rho_dev = rho - rho0
  std::vector<float> gx, gz;  // mDBC ghost-node offsets (0 for non-boundary)

  std::size_t size() const { return id.size(); }

  void resize(std::size_t n) {
    id.resize(n);
    type.resize(n);
    x.resize(n);
    z.resize(n);
    vx.resize(n);
    vz.resize(n);
    rho_dev.resize(n);
    gx.resize(n);
    gz.resize(n);
  }

  void reserve(std::size_t n) {
    id.reserve(n);
    type.reserve(n);
    x.reserve(n);
    z.reserve(n);
    vx.reserve(n);
    vz.reserve(n);
    rho_dev.reserve(n);
    gx.reserve(n);
    gz.reserve(n);
  }

  // Append one particle (used by generators and, later, by inlet refilling).
  void push_back(std::uint32_t pid, std::uint8_t t, double px, double pz, float pvx, float pvz,
                 float pdev, float pgx = 0.f, float pgz = 0.f) {
    id.push_back(pid);
    type.push_back(t);
    x.push_back(px);
    z.push_back(pz);
    vx.push_back(pvx);
    vz.push_back(pvz);
    rho_dev.push_back(pdev);
    gx.push_back(pgx);
    gz.push_back(pgz);
  }

  // Copy particle `from` over particle `to` (compaction).
  void copy_within(std::size_t from, std::size_t to) {
    id[to] = id[from];
    type[to] = type[from];
    x[to] = x[from];
    z[to] = z[from];
    vx[to] = vx[from];
    vz[to] = vz[from];
    rho_dev[to] = rho_dev[from];
    gx[to] = gx[from];
    gz[to] = gz[from];
  }

  // Append particle i of another set.
  void append_from(const ParticleSet& o, std::size_t i) {
    push_back(o.id[i], o.type[i], o.x[i], o.z[i], o.vx[i], o.vz[i], o.rho_dev[i], o.gx[i], o.gz[i]);
  }

  // Number of particles of each type.
  std::array<std::size_t, kNumTypes> count_by_type() const {
    std::array<std::size_t, kNumTypes> c{0, 0, 0, 0};
    for (std::uint8_t t : type) {
      if (t < kNumTypes) ++c[t];
    }
    return c;
  }
};

}  // namespace wcf
