// CUDA backend (skeleton). Host-side API, includable without CUDA. The device code is in
// solver_cuda.cu and runs the same physics functions (src/physics/) as the CPU backend.
// Now: structure-of-arrays allocation on the device, upload, and one force evaluation
// (EOS, mDBC boundary density, interaction gather). A later issue adds the time loop.
#pragma once

#include "core/particles.h"
#include "core/run_config.h"
#include "core/solver.h"

namespace wcf {
namespace cuda {

// True when a CUDA device can be used.
bool device_available();

// One force evaluation on the device at the given state (neighbour cells binned on the
// host). Results in the order of `ps`. Throws std::runtime_error on CUDA errors.
InteractionFields evaluate_forces(const RunConfig& cfg, const ParticleSet& ps);

}  // namespace cuda
}  // namespace wcf
