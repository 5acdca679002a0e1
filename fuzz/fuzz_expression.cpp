// libFuzzer target: fuzz/targets.hpp, expression_input.
#include "fuzz/entry.hpp"

SHOAL_FUZZ_TARGET(expression_input)
