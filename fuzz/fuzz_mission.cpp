// libFuzzer target: fuzz/targets.hpp, mission_input.
#include "fuzz/entry.hpp"

SHOAL_FUZZ_TARGET(mission_input)
