// libFuzzer harness: current profile reader (parse_current_profile, formats.md section 5).
#include "fuzz_main.h"
WCF_FUZZ_TARGET(wcf::fuzz::check_current_profile(input))
