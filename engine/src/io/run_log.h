// Run log (out/run.log, human readable) and log.csv (one row per output time).
#pragma once

#include <cstdint>
#include <string>

#include "io/atomic_file.h"

namespace wcf {

struct LogRow {
  double time = 0;
  std::uint64_t step = 0;
  double dt = 0;
  std::uint64_t n_fluid = 0, n_boundary = 0, n_inlet = 0, n_outlet = 0;
  double wall_s = 0;              // wall time since the start of the time loop
  double steps_per_s = 0;         // over the interval since the previous row
  double interactions_per_s = 0;  // neighbour pairs within 2h per second, same interval
  std::uint64_t interactions = 0; // cumulative neighbour pairs
  std::uint64_t n_created = 0, n_removed = 0;
  // open boundaries (docs/engine.md "Open boundaries and damping"); masses in kg/m, cumulative
  std::uint64_t n_inactive = 0;          // inactive buffer particles (not in snapshots)
  double mass_in_inlet = 0, mass_out_inlet = 0;    // became fluid / stopped being fluid
  double mass_in_outlet = 0, mass_out_outlet = 0;  // at the inlet / at the outlet
  double mass_fluid = 0;                 // n_fluid * mass_fluid now
};

// log.csv column header (the order of LogRow).
const char* log_csv_header();

// Where a restart resumes the logs: their sizes at the checkpoint.
struct LogSizes {
  std::uint64_t run_log = 0, log_csv = 0;
};

class RunLog {
 public:
  // Opens (truncates) DIR/run.log and DIR/log.csv and writes the csv header. Throws OutputError.
  explicit RunLog(const std::string& out_dir);
  // Restart: keeps the first `keep` bytes of each file (what the checkpoint counted; rows
  // written after it are dropped, so none is duplicated) and appends after them. Throws
  // OutputError, or InputError when a file is shorter than `keep`.
  RunLog(const std::string& out_dir, const LogSizes& keep);
  void message(const std::string& line);  // free text line in run.log (one write)
  void row(const LogRow& r);              // one line in each file (one write each)
  void sync();                            // make both durable (before a checkpoint)
  LogSizes sizes() const { return {log_.size(), csv_.size()}; }

 private:
  AppendFile log_, csv_;
};

}  // namespace wcf
