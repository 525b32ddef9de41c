// CUDA backend (sm_90). Host-side API, includable without CUDA. The device code is in
// solver_cuda.cu and runs the same physics functions (src/physics/) as the CPU backend:
// mDBC/DBC boundary density, EOS, the interaction gathers, the CFL step, the symplectic
// predictor/corrector, the instability guards, and the open inlet/outlet buffers (life cycle,
// imposed values, inactive reservoir, refilling, Flather absorption), the damping zone and
// the in-run probes (physics/probe.h, sample_probes). See docs/performance.md for the design
// (device radix sort by cell, one CUDA graph per step, dt reduced on the device, batches of
// steps between output times) and the measured figures.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/particles.h"
#include "core/run_config.h"
#include "core/solver.h"
#include "io/inlet_series.h"

namespace wcf {
namespace cuda {

// True when a CUDA device can be used.
bool device_available();

// Name of device 0 ("" when none).
std::string device_name();

struct CudaOptions {
  // Look-ahead (the driver's mode): step() runs a batch of steps on the device, up to the
  // step that reaches the next output time k*dt_out or, with probes (cfg.probe_dt > 0), the
  // next probe time j*probe_dt (the driver's rules), t_end, max_steps, an instability or
  // max_batch steps, with no host round trip in between, and then hands the steps' reports
  // back one per call. The caller must pass dt_limit = t_end - time() and may read
  // particles()/pressure() or call sample_probes() only when no report is pending
  // (pending() == 0), which holds at every output and probe time, at the end and after an
  // instability. Off: one step per call, any dt_limit, state readable after every step (tests).
  bool lookahead = false;
  long long max_steps = -1;  // look-ahead only: never run past this step count (-1: none)
  int max_batch = 2048;      // look-ahead only: steps per batch at most
  // The gather's layout: 1 (one thread per particle), 3 (row split: one thread per row of the
  // cell stencil, 3 rows at cell reach 1, 5 at 2 and 9 at 4, partial sums added in shared
  // memory; at cell reach 3 the plain gather runs) or 0 = the measured default (3 at cell
  // reach 1 and 2 below 2 M particles, else 1).
  int gather = 0;
  // Threads per listed particle in the mDBC and buffer ghost-node gathers (boundary densities,
  // buffer_impose): 16 (the candidates' terms computed in parallel, added by one thread in the
  // one-thread loop's order: the same sums) or 1 (the one-thread loop); any other value = 16.
  int ghost = 0;
  // The force gathers' neighbour loads: 2 (packed: before each gather one kernel copies
  // (x, z) and (vx, vz, rho - rho0, type) of every slot into 16-byte records,
  // ParticleView::pos / nb, so a candidate costs one vector load and a neighbour one more) or
  // 1 (the SoA arrays: six loads per neighbour); 0 = the default (1). The same values either
  // way: the results are bit for bit the same (test CudaLoop.PackedGatherIsBitIdentical).
  int packed = 0;
};

// Builds the CUDA solver for the physics selected by `cfg`. Throws std::runtime_error on
// CUDA errors (no device, out of memory) and InputError like the CPU solver. `obc`: the inlet
// series and current profile (read_open_boundary_inputs) when open_boundaries = on, as for
// make_cpu_solver. With open boundaries the device holds a fixed capacity of particle slots
// (initial particles incl. the inactive reservoir + max(25 %, 4096)); exceeding it, or more
// than 16384 refills in one step, throws std::runtime_error from step().
// Checkpoint / restart (Solver::save / restore, docs/engine.md "Restart"): save() when no
// look-ahead step is pending (as particles()), the live slots in device order; restore() into a
// solver built from the same case; bit-identical continuation on the same GPU model.
std::unique_ptr<Solver> make_cuda_solver(const RunConfig& cfg, ParticleSet particles,
                                         const CudaOptions& opt = CudaOptions{},
                                         const OpenBoundaryInputs& obc = OpenBoundaryInputs{});

// One force evaluation on the device at the given state (the state is not reordered).
// Results in the order of `ps`. Throws std::runtime_error on CUDA errors.
InteractionFields evaluate_forces(const RunConfig& cfg, const ParticleSet& ps);

// ---- benchmark support (scripts/bench-gpu, wcf-bench-gpu)
struct PhaseTime {
  std::string name;
  double us_per_step = 0;  // mean over the timed steps, device events around each phase
};

struct BenchResult {
  std::string device;
  std::size_t particles = 0;
  long long steps = 0;
  double wall_s = 0;                   // whole steps (graph, look-ahead batches), host clock
  double steps_per_s = 0;
  double pairs_per_step = 0;           // interactions per step (both half steps)
  double interactions_per_s_step = 0;  // interactions / wall time of whole steps
  double force_us = 0;                 // one interaction-gather kernel, mean (events)
  double pairs_per_force = 0;          // interactions of one gather
  double interactions_per_s_force = 0; // of the gather kernel alone
  int gather = 1;                      // layout of the gather used in the step (1, 3 = row split)
  double force_us_other = 0;           // the gather kernel in the other layout (3 <-> 1)
  double bytes_per_particle = 0;       // device memory taken by the solver / particles
  double sim_time = 0;                 // simulated time reached
  std::vector<PhaseTime> phases;       // un-graphed step with events between phases
  int ghost = 16;                      // threads per listed particle of the mDBC / buffer gathers
  int ghost_other = 1;                 // the other layout (16 <-> 1), profiled after `phases`
  std::vector<PhaseTime> phases_other; // the same profile with ghost_other
  std::size_t capacity = 0;            // device particle slots
  std::size_t n_active = 0, n_inactive = 0;  // at the end (open boundaries)
  std::uint64_t created = 0, removed = 0;     // since t = 0 (open boundaries)
};

// Runs `warmup` steps, then `steps` timed steps through the look-ahead path (a single batch
// chain, no outputs), then `profile_steps` steps phase by phase, as many again with the other
// ghost-gather layout, then times the gather kernel. gather, ghost, packed: as CudaOptions.
BenchResult benchmark(const RunConfig& cfg, ParticleSet particles, long long warmup,
                      long long steps, int profile_steps, int gather = 0,
                      const OpenBoundaryInputs& obc = OpenBoundaryInputs{}, int ghost = 0,
                      int packed = 0);

}  // namespace cuda
}  // namespace wcf
