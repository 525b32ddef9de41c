// Run log (out/run.log, human readable) and log.csv (one row per output time).
#pragma once

#include <cstdint>
#include <fstream>
#include <string>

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

class RunLog {
 public:
  // Opens (truncates) DIR/run.log and DIR/log.csv. Throws std::runtime_error.
  explicit RunLog(const std::string& out_dir);
  void message(const std::string& line);  // free text line in run.log
  void row(const LogRow& r);              // one line in each file, flushed

 private:
  std::ofstream log_, csv_;
};

}  // namespace wcf
