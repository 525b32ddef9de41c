// The resolved run configuration `run.conf` (format `wcf-run 1`, docs/formats.md section 2).
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "core/types.h"

namespace wcf {

// Bad input (configuration, particle file, command line): exit code 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct RunConfig {
  std::string format;
  std::string case_name;
  std::string particles_file;
  double gravity = 0;
  double rho0 = 0;
  double c0 = 0;
  EosKind eos = EosKind::morris;
  double tait_gamma = 0;
  double dp = 0;
  double h = 0;
  double mass_fluid = 0;
  double mass_boundary = 0;
  double visc_alpha = 0;
  double visc_boundary_factor = 1.0;  // alpha multiplier for fluid-boundary pairs
  double wall_guard = 0.1;  // kappa of physics/wall_guard.h (0: off); gencase's default
  DiffusionKind density_diffusion = DiffusionKind::none;
  double delta = 0;
  BoundaryKind boundary = BoundaryKind::dbc;
  double mdbc_det_min = 0;
  // mDBC boundary densities also at the corrector's half step (gencase's default); off: once
  // per step, from the state at t^n, kept through the corrector (docs/engine.md "Step structure").
  bool mdbc_corrector = true;
  // Hydrostatic pressure reference of Eq. (5) (physics/hydrostatic_reference.h): off, or the
  // level above which it is 0 and the height of its join [m].
  bool pressure_reference = false;
  double pressure_reference_top = 0, pressure_reference_blend = 0;
  double cfl = 0;
  double still_water_level = 0;
  double domain_xmin = 0, domain_xmax = 0, domain_zmin = 0, domain_zmax = 0;
  double rho_min = 0, rho_max = 0;
  double t_end = 0;
  double dt_out = 0;
  std::vector<std::string> output_fields;
  int threads = 0;
  // Not in run.conf: wcf-engine --cell-reach (0: the backend's default, neighbour/cell_list.h).
  // Cells of side 2h / cell_reach; changes the summation order only (round-off).
  int cell_reach = 0;

  // Open boundaries and damping (formats.md section 2.1).
  bool open_boundaries = false;
  double inlet_x = 0, outlet_x = 0;
  int buffer_layers = 0;
  std::string inlet_file;    // "" when none (still water imposed at the inlet)
  std::string current_file;  // "" when none (zero velocity imposed at the outlet)
  double outlet_level = 0;
  double obc_det_min = 0;
  // inlet_vertical_velocity: false "zero" (the paper's vz = 0 in the inlet buffer), true
  // "continuity" (physics/inlet_profile.h inlet_w_continuity)
  bool inlet_w_continuity = false;
  bool damping = false;
  double damping_x0 = 0, damping_x1 = 0, damping_beta = 0;
  bool damping_x = false, damping_z = false;  // which velocity components are damped
  // Absorbing (Flather) open boundaries (formats.md section 2.1; physics/absorbing_boundary.h).
  bool outlet_absorption = false, inlet_absorption = false;
  double absorption_strip = 0;  // width Ws of the level-measuring strip next to a buffer [m]
  double absorption_tau = 0;    // low-pass time constant of the measured level [s] (0: none)
  double outlet_strip_end = 0;  // downstream end of the outlet's strip [m] (outlet_x: next to it)
  double outlet_absorption_tau = 0;  // the outlet's low-pass time constant [s] (0: none)
  // In-run probes (formats.md section 2.2; docs/engine.md "Probes").
  std::string probes_file;  // "" when none (no probes)
  double probe_dt = 0;      // sampling interval [s]; 0 exactly when probes_file is none
};

// s without leading and trailing white space (shared by the text readers of the case directory).
std::string trim(const std::string& s);

// The keys a run.conf must hold, exactly once each.
const std::vector<std::string>& run_config_keys();

// Parse run.conf text. `source` names the file in error messages
// ("FILE:LINE: key 'k': ..."). Throws InputError.
RunConfig parse_run_config(const std::string& text, const std::string& source);

// The text of a run.conf holding every key of `c` (the inverse of parse_run_config; used by
// tests and tools that build a case in process).
std::string format_run_config(const RunConfig& c);

// Read and parse a file. Throws InputError (also when the file cannot be read).
RunConfig read_run_config(const std::string& path);

}  // namespace wcf
