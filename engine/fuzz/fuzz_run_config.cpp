// libFuzzer harness: run.conf reader (parse_run_config, formats.md section 2).
#include "fuzz_main.h"
WCF_FUZZ_TARGET(wcf::fuzz::check_run_config(input))
