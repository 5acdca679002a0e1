// libFuzzer target: fuzz/targets.hpp, patch_input.
#include "fuzz/entry.hpp"

SHOAL_FUZZ_TARGET(patch_input)
