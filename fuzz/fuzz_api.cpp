// libFuzzer target: fuzz/targets.hpp, api_input.
#include "fuzz/entry.hpp"

SHOAL_FUZZ_TARGET(api_input)
