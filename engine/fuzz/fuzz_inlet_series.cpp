// libFuzzer harness: inlet series reader (parse_inlet_series, formats.md section 4).
#include "fuzz_main.h"
WCF_FUZZ_TARGET(wcf::fuzz::check_inlet_series(input))
