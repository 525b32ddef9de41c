// The run driver: reads a case directory, runs the time loop, writes out/.
#pragma once

#include <cstdint>
#include <ostream>
#include <string>

#include "core/particles.h"
#include "core/run_config.h"

namespace wcf {

enum ExitCode : int { kExitOk = 0, kExitFailure = 1, kExitBadInput = 2, kExitInstability = 3 };

struct RunOptions {
  std::string backend = "cpu";  // cpu | cuda
  int threads = -1;             // -1: from run.conf (0 = all cores)
  long long max_steps = -1;     // -1: run to t_end
};

// Reads CASE_DIR/run.conf and its particle file, runs, writes CASE_DIR/out/.
// Returns an ExitCode; messages go to `err`.
int run_case(const std::string& case_dir, const RunOptions& opt, std::ostream& err);

// Load and validate the particle file named by cfg (throws InputError).
ParticleSet load_particles(const RunConfig& cfg, const std::string& path);

}  // namespace wcf
