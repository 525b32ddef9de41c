// Particle file / snapshot, format WCFSNAP version 1 (docs/formats.md, section 1).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/particles.h"

namespace wcf {

struct Snapshot {
  double time = 0;
  std::uint64_t step = 0;
  ParticleSet particles;            // fields absent from the file are zero; rho_dev = rho - rho0
  std::vector<float> p;             // pressure if present, else empty
  std::vector<std::string> fields;  // names present, in file order
  bool has(const std::string& name) const;
};

// Write id, type and then `fields` (names of formats.md section 1; id/type are always
// written, once). `p` must be given (size n) when "p" is requested. The file is written to
// PATH.tmp, synced and renamed to PATH (io/atomic_file.h), so a file present is complete.
// Throws OutputError when the file cannot be written (naming it), std::runtime_error on a
// bad request.
// durable = false: no fsync (AtomicFile). Field "rho" is written as rho0 + rho_dev (f32).
void write_snapshot(const std::string& path, const ParticleSet& ps, const std::vector<float>* p,
                    const std::vector<std::string>& fields, double rho0, double time,
                    std::uint64_t step, bool durable = true);

// Read and validate (magic, version, ndim, file size, reserved word, finite time, counts,
// field table: names, dtypes, alignment, bounds, overlaps; type counts) before the arrays are
// allocated. Throws InputError naming the file and what is wrong. Field "rho" (f32 or f64)
// becomes particles.rho_dev = rho - rho0, formed in double.
Snapshot read_snapshot(const std::string& path, double rho0);

}  // namespace wcf
