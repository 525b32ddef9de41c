// Restart checkpoint out/checkpoint.bin, format WCFCKPT version 1 (docs/formats.md section 6):
// the full solver state in its memory order (core/solver.h SolverState) and the driver's
// state, with the byte count and an FNV-1a 64 checksum; written atomically (io/atomic_file.h).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/solver.h"
#include "io/run_log.h"

namespace wcf {

// The run driver's state at the checkpoint (app/simulation.cpp).
struct DriverState {
  std::uint64_t next_output = 1;    // index k of the next output time k * dt_out
  std::uint64_t n_snapshots = 0;    // snapshots written (the next is snap_<n_snapshots>.bin)
  std::uint64_t interactions = 0;   // cumulative neighbour pairs (log.csv)
  std::uint64_t last_row_step = 0;  // step of the last log.csv row
  double last_dt = 0;               // dt of the last step (log.csv)
  double wall_s = 0;                // wall time of the time loop so far, all runs together
  LogSizes logs;                    // run.log / log.csv sizes at the checkpoint
  std::uint32_t restarts = 0;       // restarts so far
};

struct Checkpoint {
  std::uint64_t case_hash = 0;  // case_hash() of the case directory that wrote it
  std::string backend;          // backend that wrote it (informative)
  std::int32_t threads = 0;     // OpenMP threads of the run that wrote it (informative)
  SolverState solver;
  DriverState driver;
};

// FNV-1a 64 of a byte range, continuing from h.
constexpr std::uint64_t kFnvOffset = 14695981039346656037ull;  // 0xcbf29ce484222325
std::uint64_t fnv1a64(const void* data, std::size_t bytes, std::uint64_t h = kFnvOffset);

// Hash of the named files' contents (and their order). Throws InputError if one cannot be read.
std::uint64_t hash_files(const std::vector<std::string>& paths);

// Write atomically (PATH.tmp, fsync, rename, directory fsync; durable = false: no fsync).
// Throws OutputError.
void write_checkpoint(const std::string& path, const Checkpoint& ck, bool durable = true);

// Read and verify (magic, version, byte count, checksum, array sizes). Throws InputError
// naming the file and what is wrong.
Checkpoint read_checkpoint(const std::string& path);

}  // namespace wcf
