// libFuzzer entry point shared by the harnesses: one reader per binary, the check of
// fuzz_checks.h; an InvariantViolation (nonsense accepted) aborts with its message, any
// exception other than wcf::InputError propagates and terminates (a crash libFuzzer records).
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>

#include "fuzz_checks.h"

#define WCF_FUZZ_TARGET(CHECK_CALL)                                                  \
  extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, std::size_t size) { \
    const std::string input(reinterpret_cast<const char*>(data), size);              \
    try {                                                                            \
      (void)(CHECK_CALL);                                                            \
    } catch (const ::wcf::fuzz::InvariantViolation& e) {                             \
      std::fprintf(stderr, "wcf-fuzz: INVARIANT VIOLATED: %s\n", e.what());          \
      std::abort();                                                                  \
    }                                                                                \
    return 0;                                                                        \
  }
