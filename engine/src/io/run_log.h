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
