// wcf-engine CASE_DIR [--backend cpu|cuda] [--threads N] [--cell-reach R] [--max-steps N]
//            [--restart] [--progress S] [--checkpoint-every S] [--no-fsync]
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>

#include "app/simulation.h"
#include "neighbour/cell_list.h"

namespace {

const char* kUsage =
    "usage: wcf-engine CASE_DIR [--backend cpu|cuda] [--threads N] [--cell-reach R]\n"
    "                  [--max-steps N] [--restart] [--progress S] [--checkpoint-every S]\n"
    "                  [--no-fsync]\n"
    "\n"
    "Weakly compressible SPH engine of the wave-current flume. Reads CASE_DIR/run.conf and\n"
    "the particle file it names (docs/formats.md), writes CASE_DIR/out/: snap_NNNNN.bin at\n"
    "t = 0 and every dt_out, run.log, log.csv and checkpoint.bin (the state at an output time,\n"
    "for --restart). Every file is written so that a run killed at any instant leaves it\n"
    "complete or absent (docs/reliability.md).\n"
    "\n"
    "  --backend cpu|cuda  backend (default cpu). cuda: the whole time loop on one GPU (sm_90),\n"
    "                      open inlet/outlet buffers, absorption and damping included;\n"
    "                      checkpoints and --restart as on the CPU\n"
    "  --threads N         OpenMP threads (overrides run.conf 'threads'; 0 = all cores)\n"
    "  --cell-reach R      neighbour-search cells of side 2h/R, R = 1..4 (0, the default: the\n"
    "                      backend's fastest measured, 4 on both). Changes the order of\n"
    "                      the sums only (round-off); --restart is bit-identical with the same R\n"
    "  --max-steps N       stop when the step counter reaches N (benchmarks; counted from t = 0\n"
    "                      across restarts)\n"
    "  --restart           continue from CASE_DIR/out/checkpoint.bin (same case: run.conf and the\n"
    "                      files it names unchanged); keeps the earlier snapshots and appends to\n"
    "                      run.log and log.csv. Bit-identical to an uninterrupted run with the\n"
    "                      same backend (cpu: same thread count; cuda: same GPU model); a\n"
    "                      checkpoint of the other backend continues within round-off\n"
    "  --progress S        a progress line (t of t_end, %, steps/s, wall, ETA) on stderr and in\n"
    "                      run.log every S seconds of wall time (default 30; 0 = none)\n"
    "  --checkpoint-every S  write checkpoint.bin at an output time once S seconds of wall time\n"
    "                      have passed since the last one (default 60; 0 = at every output\n"
    "                      time), and always at t = 0 and at the end or a --max-steps stop;\n"
    "                      a --restart after a kill redoes at most about S seconds of work\n"
    "  --no-fsync          do not sync outputs to disk: files stay complete or absent when the\n"
    "                      process is killed, not when the machine fails (short test runs)\n"
    "  --help              this text\n"
    "\n"
    "exit status: 0 success, 1 other error, 2 bad input (case directory, command line, or the\n"
    "checkpoint of --restart: absent, corrupt or of another case), 3 instability, 4 an output\n"
    "file could not be written (disk full, file size limit, out/ not a directory or not\n"
    "writable; the message names the path; the files written before stay complete)\n";

bool parse_int(const char* s, long long& v) {
  char* end = nullptr;
  v = std::strtoll(s, &end, 10);
  return *s != '\0' && *end == '\0';
}

}  // namespace

int main(int argc, char** argv) {
  wcf::RunOptions opt;
  std::string case_dir;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const char* name) -> const char* {
      if (i + 1 >= argc) {
        std::cerr << "wcf-engine: error: " << name << " needs a value\n" << kUsage;
        std::exit(wcf::kExitBadInput);
      }
      return argv[++i];
    };
    if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      return wcf::kExitOk;
    } else if (a == "--backend") {
      opt.backend = value("--backend");
    } else if (a == "--threads") {
      long long v;
      const char* s = value("--threads");
      if (!parse_int(s, v) || v < 0 || v > 4096) {
        std::cerr << "wcf-engine: error: --threads: expected an integer >= 0, got '" << s << "'\n";
        return wcf::kExitBadInput;
      }
      opt.threads = static_cast<int>(v);
    } else if (a == "--cell-reach") {
      long long v;
      const char* s = value("--cell-reach");
      if (!parse_int(s, v) || v < 0 || v > wcf::kMaxCellReach) {
        std::cerr << "wcf-engine: error: --cell-reach: expected an integer from 0 to "
                  << wcf::kMaxCellReach << ", got '" << s << "'\n";
        return wcf::kExitBadInput;
      }
      opt.cell_reach = static_cast<int>(v);
    } else if (a == "--max-steps") {
      long long v;
      const char* s = value("--max-steps");
      if (!parse_int(s, v) || v < 0) {
        std::cerr << "wcf-engine: error: --max-steps: expected an integer >= 0, got '" << s << "'\n";
        return wcf::kExitBadInput;
      }
      opt.max_steps = v;
    } else if (a == "--no-fsync") {
      opt.fsync = false;
    } else if (a == "--restart") {
      opt.restart = true;
    } else if (a == "--progress") {
      const char* s = value("--progress");
      char* end = nullptr;
      const double v = std::strtod(s, &end);
      if (*s == '\0' || *end != '\0' || !(v >= 0) || v > 1e9) {
        std::cerr << "wcf-engine: error: --progress: expected seconds >= 0, got '" << s << "'\n";
        return wcf::kExitBadInput;
      }
      opt.progress_s = v;
    } else if (a == "--checkpoint-every") {
      const char* s = value("--checkpoint-every");
      char* end = nullptr;
      const double v = std::strtod(s, &end);
      if (*s == '\0' || *end != '\0' || !(v >= 0) || v > 1e9) {
        std::cerr << "wcf-engine: error: --checkpoint-every: expected seconds >= 0, got '" << s
                  << "'\n";
        return wcf::kExitBadInput;
      }
      opt.checkpoint_every_s = v;
    } else if (!a.empty() && a[0] == '-') {
      std::cerr << "wcf-engine: error: unknown option '" << a << "'\n" << kUsage;
      return wcf::kExitBadInput;
    } else if (case_dir.empty()) {
      case_dir = a;
    } else {
      std::cerr << "wcf-engine: error: more than one CASE_DIR ('" << case_dir << "', '" << a
                << "')\n";
      return wcf::kExitBadInput;
    }
  }
  if (case_dir.empty()) {
    std::cerr << "wcf-engine: error: CASE_DIR missing\n" << kUsage;
    return wcf::kExitBadInput;
  }
  // A file size limit (RLIMIT_FSIZE) then fails the write with EFBIG, reported with the path,
  // instead of killing the process.
  std::signal(SIGXFSZ, SIG_IGN);
  return wcf::run_case(case_dir, opt, std::cerr);
}
