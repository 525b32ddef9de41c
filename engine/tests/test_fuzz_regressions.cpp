// Replays the fuzzing corpus and every crash the fuzzers found (engine/fuzz/corpus/<target>/,
// engine/fuzz/regressions/<target>/; docs/fuzzing.md) through the readers with the invariant
// checks of the fuzz harnesses, in the default build (no clang/libFuzzer needed).
// Corpus files are real case files: each must be accepted. Regression files must be rejected
// with a clean InputError, unless the name contains ".accept." (accepted, invariants hold).
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "../fuzz/fuzz_checks.h"

namespace fs = std::filesystem;
using wcf::fuzz::Outcome;

namespace {

std::vector<fs::path> files_in(const fs::path& dir) {
  std::vector<fs::path> out;
  if (fs::is_directory(dir))
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_regular_file() && e.path().filename().string()[0] != '.') out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

Outcome run_target(const std::string& target, const std::string& bytes) {
  if (target == "run_config") return wcf::fuzz::check_run_config(bytes);
  if (target == "inlet_series") return wcf::fuzz::check_inlet_series(bytes);
  if (target == "current_profile") return wcf::fuzz::check_current_profile(bytes);
  const fs::path scratch = fs::temp_directory_path() / ("wcf-fuzz-regression-" + std::to_string(::getpid()) + ".bin");
  return wcf::fuzz::check_snapshot(bytes, scratch.string());
}

void replay(const std::string& target) {
  const fs::path root = WCF_FUZZ_DIR;
  const auto corpus = files_in(root / "corpus" / target);
  ASSERT_FALSE(corpus.empty()) << "no corpus in " << (root / "corpus" / target);
  for (const auto& f : corpus) {
    SCOPED_TRACE(f.string());
    Outcome o = Outcome::rejected;
    EXPECT_NO_THROW(o = run_target(target, slurp(f)));
    EXPECT_EQ(o, Outcome::accepted) << "a real " << target << " file is rejected";
  }
  for (const auto& f : files_in(root / "regressions" / target)) {
    SCOPED_TRACE(f.string());
    const bool accept = f.filename().string().find(".accept.") != std::string::npos;
    Outcome o = accept ? Outcome::rejected : Outcome::accepted;
    EXPECT_NO_THROW(o = run_target(target, slurp(f)));
    EXPECT_EQ(o, accept ? Outcome::accepted : Outcome::rejected);
  }
}

}  // namespace

TEST(FuzzRegressions, RunConfig) { replay("run_config"); }
TEST(FuzzRegressions, InletSeries) { replay("inlet_series"); }
TEST(FuzzRegressions, CurrentProfile) { replay("current_profile"); }
TEST(FuzzRegressions, Snapshot) { replay("snapshot"); }
