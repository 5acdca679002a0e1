// Per-thread buffers reused from call to call, so the per-step hot path does not allocate.
// A function that uses them stays pure: they carry nothing from one call to the next that is
// read before it is written. Eigen resizes a buffer on assignment when the size changes.
#pragma once

namespace shoal {

template <class Buffers>
Buffers& scratch_buffers() {
    thread_local Buffers buffers;
    return buffers;
}

}  // namespace shoal
