// libFuzzer target: fuzz/targets.hpp, recording_input.
#include "fuzz/entry.hpp"

SHOAL_FUZZ_TARGET(recording_input)
