// libFuzzer harness: particle file / snapshot reader (read_snapshot, formats.md section 1).
// read_snapshot reads a path, so each input is written to a scratch file of this process: in
// $WCF_FUZZ_SCRATCH, else /dev/shm (memory; a disk-backed /tmp makes this ~40x slower), else
// the temporary directory.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>

#include "fuzz_main.h"

namespace {
const std::string& scratch() {
  static const std::string path = [] {
    namespace fs = std::filesystem;
    std::error_code ec;
    fs::path dir = fs::temp_directory_path();
    if (const char* env = std::getenv("WCF_FUZZ_SCRATCH"); env && *env)
      dir = env;
    else if (fs::is_directory("/dev/shm", ec))
      dir = "/dev/shm";
    return (dir / ("wcf-fuzz-snapshot-" + std::to_string(getpid()) + ".bin")).string();
  }();
  return path;
}
}  // namespace

WCF_FUZZ_TARGET(wcf::fuzz::check_snapshot(input, scratch()))
