// Per-thread buffers reused from call to call, so the per-step hot path does not allocate.
// A function that uses them stays pure: they carry nothing from one call to the next that is
// read before it is written. Eigen resizes a buffer on assignment when the size changes.
#pragma once

namespace shoal {

// Doubles a buffer is first made to hold at least: the most a parallel block hands it (256
// links x 5 components, sim/engine/parallel.hpp checks). Threads take blocks as they come, so a
// thread may meet a short block of a kind before a full one, or its first block of a kind long
// after the others: each kind of buffer registers a warmer (at static initialisation) that makes
// this thread's buffers of the kind this large, and the stages' thread pool runs them all on every
// thread it starts (the no-allocation test).
inline constexpr long kScratchDoubles = 5 * 256;

// Registers warm, called by warm_scratch(); returns true (for a namespace-scope initialiser).
bool register_scratch_warmer(void (*warm)());
// Makes every registered kind of this thread's buffers kScratchDoubles large.
void warm_scratch();

template <class Buffers>
Buffers& scratch_buffers() {
    thread_local Buffers buffers;
    return buffers;
}

}  // namespace shoal
