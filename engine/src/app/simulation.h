// The run driver: reads a case directory, runs the time loop, writes out/.
#pragma once

#include <cstdint>
#include <ostream>
#include <string>

#include "core/particles.h"
#include "core/run_config.h"

namespace wcf {

// Exit status of wcf-engine (main.cpp usage, docs/formats.md section 7).
enum ExitCode : int {
  kExitOk = 0,
  kExitFailure = 1,      // other error
  kExitBadInput = 2,     // case directory, command line, checkpoint (--restart)
  kExitInstability = 3,  // the run became unstable
  kExitOutput = 4,       // an output file could not be written (disk full, size limit, out/ not a
                         // directory or not writable); the message names the path
};

struct RunOptions {
  std::string backend = "cpu";  // cpu | cuda
  int threads = -1;             // -1: from run.conf (0 = all cores)
  int cell_reach = 0;           // cells of side 2h / cell_reach (0: the backend's default)
  long long max_steps = -1;     // -1: run to t_end (the step counter of the whole run)
  bool restart = false;         // continue from CASE_DIR/out/checkpoint.bin
  double progress_s = 30;       // wall seconds between progress lines (<= 0: none)
  bool fsync = true;            // sync outputs to disk (false: complete-or-absent after a
                                // killed process only, not after a machine crash)
  double checkpoint_every_s = 60;  // wall seconds between checkpoints, each at an output time
                                   // (0: at every output time); always one at t = 0 and the end
};

// Reads CASE_DIR/run.conf and its particle file, runs, writes CASE_DIR/out/.
// Returns an ExitCode; messages go to `err`.
int run_case(const std::string& case_dir, const RunOptions& opt, std::ostream& err);

// Load and validate the particle file named by cfg: the header before anything is allocated
// (read_snapshot), then every particle; one message line per failure (the first 20 listed).
// Throws InputError.
ParticleSet load_particles(const RunConfig& cfg, const std::string& path);

// Hash of what a run depends on: run.conf and the files it names (particles, inlet series,
// current profile). A checkpoint stores it; --restart refuses a checkpoint of another case.
std::uint64_t case_hash(const std::string& case_dir, const RunConfig& cfg);

}  // namespace wcf
