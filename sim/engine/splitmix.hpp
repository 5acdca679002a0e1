// splitmix64 (Steele, Lea, Flood 2014): the counter-based hash behind the channel's per-message
// loss draws and the modem's per-pair draws, so that a draw depends only on what it is for (its
// seed, link or pair, and message or window), never on the order the draws are taken in.
#pragma once

#include <cstdint>

namespace shoal {

inline std::uint64_t splitmix64(std::uint64_t x) {
    x += 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
}

}  // namespace shoal
