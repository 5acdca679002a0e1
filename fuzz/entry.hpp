// libFuzzer's side of a target: a finding is printed and aborts, so that libFuzzer keeps the
// input (crash-*) and stops.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "fuzz/targets.hpp"

#define SHOAL_FUZZ_TARGET(function)                                                             \
    extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {         \
        const std::string finding =                                                             \
            shoal::fuzz::function(std::string_view(reinterpret_cast<const char*>(data), size)); \
        if (!finding.empty()) {                                                                 \
            std::fprintf(stderr, "shoal fuzz finding (%s): %s\n", #function, finding.c_str());  \
            std::abort();                                                                       \
        }                                                                                       \
        return 0;                                                                               \
    }
