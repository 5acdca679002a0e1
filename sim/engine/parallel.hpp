// The deterministic partition of the parallel stages: fixed blocks of followers (or links) that
// do not depend on the thread count, so that every element is computed by the same operations
// in the same order whatever the number of threads. Blocks of 64 followers are 320 doubles,
// a whole number of 64-byte vector packets: each block starts aligned, and only the fleet's last
// block has a scalar tail, as a single pass over the whole fleet does (Eigen's vectorised exp and
// log differ in the last bit from the scalar ones, so where the tail falls matters).
#pragma once

#include "control/scratch.hpp"

namespace shoal {

inline constexpr long kFollowerBlock = 64;
inline constexpr long kLinkBlock = 256;
static_assert(5 * kLinkBlock <= kScratchDoubles && 5 * kFollowerBlock <= kScratchDoubles,
              "a block's scratch must fit the first allocation (control/scratch.hpp)");

// Calls fn(ctx, b) for every block b in [0, blocks), on up to `threads` threads: the calling
// thread and the workers of its pool (sim/engine/parallel.cpp), which take blocks as they come. It
// returns once every block is done, not once every worker has woken, so that on a loaded
// machine a descheduled worker costs nothing: the caller takes its blocks. fn must not call
// run_blocks itself.
void run_blocks(int threads, long blocks, void (*fn)(void*, long), void* ctx);

// for_blocks(threads, count, block, f): f(begin, length) over [0, count) in blocks of `block`.
template <class F>
void for_blocks(int threads, long count, long block, F&& f) {
    const long blocks = (count + block - 1) / block;
    if (threads <= 1 || blocks <= 1) {
        for (long b = 0; b < blocks; ++b) f(b * block, b + 1 < blocks ? block : count - b * block);
        return;
    }
    struct Context {
        F* f;
        long count, block, blocks;
    } ctx{&f, count, block, blocks};
    run_blocks(
        threads, blocks,
        [](void* p, long b) {
            auto* c = static_cast<Context*>(p);
            (*c->f)(b * c->block, b + 1 < c->blocks ? c->block : c->count - b * c->block);
        },
        &ctx);
}

}  // namespace shoal
