// Backend-independent solver interface: one virtual call per time step; everything inside a
// step (the particle loops) is compiled for the physics selected at start.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/particles.h"
#include "physics/guards.h"

namespace wcf {

// Forces of one evaluation at the current state (for tests and backend comparison).
struct InteractionFields {
  std::vector<float> ax, az, drho;  // per particle, in particles() order
  std::vector<float> rho_dev;       // rho - rho0 used (boundary densities after mDBC)
  std::uint64_t pairs = 0;
  double mu_max = 0, acc_max = 0, c_max = 0;
};

// Where and when a run became unstable.
struct Instability {
  Fault fault = Fault::none;
  std::uint32_t id = 0;
  std::uint8_t type = 0;
  double x = 0, z = 0;
  float vx = 0, vz = 0;
  double rho = 0;         // density rho0 + rho_dev [kg/m^3]
  double t = 0;           // simulated time at the end of the failing step
  std::uint64_t step = 0; // step counter at the end of the failing step
  double dt = 0;
  std::string describe() const;
};

// The instability record of particle a of a particle set (CPU and GPU backends alike).
template <class Particles>
Instability instability_of(const Particles& ps, std::size_t a, Fault f, double rho0, double t,
                           std::uint64_t step, double dt) {
  Instability in;
  in.fault = f;
  in.id = ps.id[a];
  in.type = ps.type[a];
  in.x = ps.x[a];
  in.z = ps.z[a];
  in.vx = ps.vx[a];
  in.vz = ps.vz[a];
  in.rho = rho0 + ps.rho_dev[a];
  in.t = t;
  in.step = step;
  in.dt = dt;
  return in;
}

// Open-boundary bookkeeping (docs/engine.md, "Open boundaries and damping"). Masses are
// cumulative since t = 0, per unit width [kg/m]; index 0 the inlet, 1 the outlet.
struct OpenBoundaryCounters {
  std::uint64_t n_inactive = 0;     // inactive buffer particles now (held by the solver, above
                                    // the imposed surface; not in particles())
  double mass_in[2] = {0, 0};       // buffer particles that became fluid
  double mass_out[2] = {0, 0};      // fluid that became buffer or was removed in a buffer
  // Absorbing open boundaries (physics/absorbing_boundary.h; 0 where off), index as above:
  double eta_raw[2] = {0, 0};       // measured level minus target at the last step [m]
  double eta_filtered[2] = {0, 0};  // the same, low-passed (what the correction uses) [m]
  double du[2] = {0, 0};            // velocity correction now imposed in the buffer [m/s]
};

// The complete dynamic state of a solver between two steps (a checkpoint, io/checkpoint.h):
// restoring it into a solver built from the same case and continuing gives the same steps as
// never having stopped. Particle sets are in the solver's memory order: the life cycle and the
// stable sort by cell at the start of the next step depend on that order, so keeping it makes
// the continuation bit-identical on the CPU with the same thread count (docs/engine.md
// "Restart").
struct SolverState {
  ParticleSet active;    // particles() (all fields incl. gx, gz)
  ParticleSet inactive;  // the inactive buffer reservoir (open boundaries; else empty)
  double t = 0;
  std::uint64_t step = 0;
  std::uint64_t created = 0, removed = 0;
  std::uint64_t next_id = 0;  // id of the next particle created
  OpenBoundaryCounters counters;  // n_inactive is inactive.size()
  double last_dt = 0;             // the step just taken (the absorption low pass spans it)
  double absorb_h0[2] = {0, 0};   // strip column heights at t = 0 (absorption reference)
};

// The checks of a state to restore that do not depend on the backend: time finite and >= 0,
// particles present and within 32-bit indices, types valid (the reservoir holds only buffer
// particles, and only with open boundaries), next_id above every id. Throws InputError
// ("restart state: ...").
void check_restorable(const SolverState& s, bool open_boundaries);

// An in-run probe (docs/engine.md "Probes"; physics/probe.h): a surface-elevation gauge at x
// or a velocity gauge at (x, z), engine frame.
struct ProbeSpec {
  enum class Kind { eta, velocity };
  std::string name;
  Kind kind = Kind::eta;
  double x = 0, z = 0;  // z: velocity probes only
  int values() const { return kind == Kind::eta ? 1 : 2; }  // eta | u, w
};

struct StepReport {
  double dt = 0;           // step taken
  double dt_cfl = 0;       // CFL step before clamping to dt_limit
  std::uint64_t pairs = 0; // neighbour pairs evaluated (within 2h), both half steps
  bool failed = false;
  Instability instability;
};

class Solver {
 public:
  virtual ~Solver() = default;
  // Advance one step of at most dt_limit.
  virtual StepReport step(double dt_limit) = 0;
  // Current state (a device backend downloads it first).
  virtual const ParticleSet& particles() = 0;
  // Pressure from the EOS for every particle, in particles() order.
  virtual void pressure(std::vector<float>& p) = 0;
  // One force evaluation at the current state without advancing it.
  virtual void evaluate_forces(InteractionFields& out) = 0;
  virtual double time() const = 0;
  virtual std::uint64_t step_count() const = 0;
  virtual std::uint64_t created() const = 0;  // particles created so far (open boundaries)
  virtual std::uint64_t removed() const = 0;  // particles removed so far
  // Open-boundary counters (zero for a backend or case without open boundaries).
  virtual OpenBoundaryCounters open_boundary_counters() const { return {}; }
  virtual std::string name() const = 0;
  // Checkpoint / restart. A backend that overrides save/restore returns true here; the
  // defaults throw std::runtime_error "restart is not supported by backend NAME".
  virtual bool supports_restart() const { return false; }
  // The state between steps (a device backend downloads it).
  virtual void save(SolverState& out);
  // Replace the state of a solver constructed from the same case. Throws InputError when the
  // state does not fit this solver's case (types, open boundaries off but a reservoir, ...).
  virtual void restore(const SolverState& in);
  // In-run probes. A backend that overrides sample_probes returns true here; the default
  // sample_probes throws std::runtime_error "probes are not supported by backend NAME".
  virtual bool supports_probes() const { return false; }
  // Sample every probe at the current state (between steps): `out` gets, in `probes` order,
  // eta = z_surface - still_water_level [m] for an eta probe and u, w [m/s] for a velocity
  // probe (ProbeSpec::values() numbers each); NaN where the probe is dry / has no fluid.
  virtual void sample_probes(const std::vector<ProbeSpec>& probes, std::vector<double>& out);
};

}  // namespace wcf
