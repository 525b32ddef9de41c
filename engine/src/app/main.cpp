// wcf-engine CASE_DIR [--backend cpu|cuda] [--threads N] [--max-steps N]
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>

#include "app/simulation.h"

namespace {

const char* kUsage =
    "usage: wcf-engine CASE_DIR [--backend cpu|cuda] [--threads N] [--max-steps N]\n"
    "\n"
    "Weakly compressible SPH engine of the wave-current flume. Reads CASE_DIR/run.conf and\n"
    "the particle file it names (docs/formats.md), writes CASE_DIR/out/: snap_NNNNN.bin at\n"
    "t = 0 and every dt_out, run.log and log.csv.\n"
    "\n"
    "  --backend cpu|cuda  backend (default cpu; cuda: tanks only, open boundaries not yet)\n"
    "  --threads N         OpenMP threads (overrides run.conf 'threads'; 0 = all cores)\n"
    "  --max-steps N       stop after N time steps (benchmarks)\n"
    "  --help              this text\n"
    "\n"
    "exit status: 0 success, 2 bad input, 3 instability (message on stderr), 1 other error\n";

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
    } else if (a == "--max-steps") {
      long long v;
      const char* s = value("--max-steps");
      if (!parse_int(s, v) || v < 0) {
        std::cerr << "wcf-engine: error: --max-steps: expected an integer >= 0, got '" << s << "'\n";
        return wcf::kExitBadInput;
      }
      opt.max_steps = v;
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
  return wcf::run_case(case_dir, opt, std::cerr);
}
