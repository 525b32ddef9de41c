// Compile-time feature switches, for the "model only what a scene requires" benchmark
// (scripts/bench-features, docs/performance.md). A normal build has every feature; a build
// configured with -DWCF_COMPILE_OUT=open_boundaries;damping defines WCF_NO_OPEN_BOUNDARIES /
// WCF_NO_DAMPING, and the solver's open-boundary / damping passes become dead code the compiler
// removes. Such a build refuses a case that asks for a feature it lacks.
#pragma once

#include <string>

#include "core/run_config.h"

namespace wcf {

#ifdef WCF_NO_OPEN_BOUNDARIES
constexpr bool kHaveOpenBoundaries = false;  // inlet/outlet buffers and absorption
#else
constexpr bool kHaveOpenBoundaries = true;
#endif
#ifdef WCF_NO_DAMPING
constexpr bool kHaveDamping = false;  // damping zone, Eqs. (31)-(32)
#else
constexpr bool kHaveDamping = true;
#endif

// Throws InputError when the case needs a feature this build compiled out.
inline void require_features(const RunConfig& cfg) {
  auto missing = [](const std::string& key) {
    throw InputError("run.conf: " + key +
                     " = on, but this wcf-engine was built without it (WCF_COMPILE_OUT); "
                     "use a normal build");
  };
  if (!kHaveOpenBoundaries && cfg.open_boundaries) missing("open_boundaries");
  if (!kHaveDamping && cfg.damping) missing("damping");
}

}  // namespace wcf
