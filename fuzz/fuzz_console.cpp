// libFuzzer target: fuzz/targets.hpp, console_input.
#include "fuzz/entry.hpp"

SHOAL_FUZZ_TARGET(console_input)
