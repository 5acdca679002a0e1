// The samplers' random numbers: SplitMix64 and exact transforms of its output, so that a seed
// gives the same points with any compiler and standard library (the distributions of <random>
// are implementation-defined).
#pragma once

#include <cstdint>

namespace shoal {

class SweepRng {
  public:
    explicit SweepRng(std::uint64_t seed) : state_(seed) {}
    std::uint64_t next() {
        std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
        return z ^ (z >> 31);
    }
    double uniform() { return double(next() >> 11) * 0x1.0p-53; }            // [0, 1)
    long below(long n) { return static_cast<long>(uniform() * double(n)); }  // [0, n), 0 < n < 2^53

  private:
    std::uint64_t state_;
};

}  // namespace shoal
