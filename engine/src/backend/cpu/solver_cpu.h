// CPU (OpenMP) backend: loops over particles calling the physics of src/physics/.
#pragma once

#include <memory>

#include "core/particles.h"
#include "core/run_config.h"
#include "core/solver.h"
#include "io/inlet_series.h"

namespace wcf {

// Builds the CPU solver for the physics selected by `cfg` (EOS x density diffusion x
// boundary, dispatched once here). Takes ownership of the initial particles. `obc` holds the
// inlet series and current profile (read_open_boundary_inputs) when open_boundaries = on.
// Throws InputError when the open-boundary setup is inconsistent with the particles.
std::unique_ptr<Solver> make_cpu_solver(const RunConfig& cfg, ParticleSet particles,
                                        const OpenBoundaryInputs& obc = {});

}  // namespace wcf
