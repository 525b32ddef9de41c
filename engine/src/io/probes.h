// In-run probes: the probe list of a case (CASE_DIR/probes.csv, docs/formats.md section 2.2)
// and the sampled series out/probes.csv (section 3), written one whole line per write(2).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/solver.h"
#include "io/atomic_file.h"

namespace wcf {

// Parse the text of a probe list: header `name,kind,x,z`, then one probe a line: kind `eta`
// (z empty) or `velocity` (z required); names of [A-Za-z0-9_.-], unique; x, z finite decimal
// numbers. `source` names the file in messages ("FILE:LINE: ..."). Throws InputError.
std::vector<ProbeSpec> parse_probes(const std::string& text, const std::string& source);
std::vector<ProbeSpec> read_probes(const std::string& path);  // InputError also when unreadable

// Header of out/probes.csv: time, then <name>_eta or <name>_u,<name>_w per probe, in order.
std::string probe_csv_header(const std::vector<ProbeSpec>& probes);

// One row: time and the values of Solver::sample_probes (17 significant digits for time,
// 9 for values; NaN as "nan").
std::string probe_csv_row(double time, const std::vector<double>& values);

class ProbeLog {
 public:
  // Fresh run: truncates OUT_DIR/probes.csv and writes the header. Throws OutputError.
  void open(const std::string& out_dir, const std::vector<ProbeSpec>& probes);
  // Restart from a checkpoint at time t_ck: keeps the header (which must equal this case's)
  // and the rows with time <= t_ck (those written up to the checkpoint), drops the later ones
  // (they are sampled again), and appends after them. Throws InputError when the file is
  // missing or its header differs, OutputError when it cannot be written.
  void open_resumed(const std::string& out_dir, const std::vector<ProbeSpec>& probes, double t_ck);
  void row(double time, const std::vector<double>& values) { f_.append(probe_csv_row(time, values)); }
  void sync() { f_.sync(); }
  std::uint64_t size() const { return f_.size(); }

 private:
  AppendFile f_;
};

}  // namespace wcf
