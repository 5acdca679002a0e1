#include "sim/parallel.hpp"

namespace shoal {

void run_blocks(int threads, long blocks, void (*fn)(void*, long), void* ctx) {
#pragma omp parallel for num_threads(threads) schedule(static)
    for (long b = 0; b < blocks; ++b) fn(ctx, b);
}

}  // namespace shoal
