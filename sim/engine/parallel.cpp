// The parallel stages' thread pool. The caller publishes a call, takes blocks itself, and waits
// only for blocks already taken, never for a thread to arrive: on a shared machine the last
// thread is often descheduled, and a fork-join region that waits for every thread at every
// stage (OpenMP's, an earlier version) made two threads slower than one. Workers spin briefly
// between calls (the next stage follows within microseconds), then sleep. Each claim takes a
// share of what is left (guided scheduling): the first about 1/threads of the call, then less
// and less, so that a pass of 16 blocks costs a handful of claims instead of 16, since every
// claim moves the ticket's cache line between the cores. The measurements behind these choices
// are in docs/performance.md ("Fleets of thousands"); BM_ForBlocksPass times one pass.
#include "sim/engine/parallel.hpp"

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <memory>
#include <thread>
#include <vector>

namespace shoal {

namespace {

// A call's ticket: (generation << 40) | (front << 20) | back, the blocks [front, back) still
// unclaimed, so that a claim checks the call and takes a block in one compare-and-swap. The
// caller claims from the front and the workers from the back: each thread then gets about the
// same part of the fleet in every pass (links are sorted by receiver, so a link pass's front is
// the follower pass's front too), and the data one pass writes is in the cache of the core that
// reads it next. Claimed from one end, the blocks go to either thread by chance in every pass
// and most of them cross between the cores' caches.
constexpr int kGenerationShift = 40, kFrontShift = 20;
constexpr std::uint64_t kField = (std::uint64_t{1} << kFrontShift) - 1;
constexpr std::uint64_t kGenerations = std::uint64_t{1} << (64 - kGenerationShift);
// Pauses a worker spins for the next call before it sleeps, and the caller for the blocks in
// flight before it yields its core to the worker holding them (about 0.1 ms each).
constexpr int kSpins = 4000;

void relax() {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#else
    std::this_thread::yield();
#endif
}

std::uint64_t generation_of(std::uint64_t ticket) {
    return ticket >> kGenerationShift;
}

class BlockPool {
  public:
    // Every thread's scratch buffers are warmed before the first call (control/scratch.hpp):
    // which blocks a thread gets, and when, is not fixed, and a step must not allocate.
    explicit BlockPool(int threads) : threads_(std::uint64_t(threads)) {
        warm_scratch();
        std::atomic<int> warmed{0};
        for (int k = 1; k < threads; ++k) {
            workers_.emplace_back([this, &warmed] {
                warm_scratch();
                warmed.fetch_add(1);
                work();
            });
        }
        while (warmed.load() < threads - 1) std::this_thread::yield();
    }
    ~BlockPool() {
        stop_.store(true);
        ticket_.store(((generation_ + 1) % kGenerations) << kGenerationShift);
        ticket_.notify_all();
        for (std::thread& t : workers_) t.join();
    }
    BlockPool(const BlockPool&) = delete;
    BlockPool& operator=(const BlockPool&) = delete;

    int threads() const { return static_cast<int>(threads_); }

    void run(long blocks, void (*fn)(void*, long), void* ctx) {
        for (long first = 0; first < blocks; first += long(kField)) {
            const long count = std::min(blocks - first, long(kField));
            // No block of the last call is claimable any more: the workers read these only
            // after claiming one of this call's.
            fn_ = fn;
            ctx_ = ctx;
            base_ = first;
            done_.store(0, std::memory_order_relaxed);
            generation_ = (generation_ + 1) % kGenerations;
            const std::uint64_t t = (generation_ << kGenerationShift) | std::uint64_t(count);
            ticket_.store(t);
            if (sleepers_.load() > 0) ticket_.notify_all();
            long block = 0, taken = 0;
            while (claim(t, true, block, taken)) {
                for (long b = block; b < block + taken; ++b) fn(ctx, first + b);
                done_.fetch_add(taken, std::memory_order_release);
            }
            for (int spins = 0; done_.load(std::memory_order_acquire) < count;) {
                if (++spins < kSpins) {
                    relax();
                } else {
                    std::this_thread::yield();
                }
            }
        }
    }

  private:
    // Claims the first (`front`) or the last unclaimed blocks of the call `ticket` published:
    // [block, block + taken), a 1/threads share of those left (at least one); false once none
    // is left.
    bool claim(std::uint64_t ticket, bool front, long& block, long& taken) {
        const std::uint64_t generation = generation_of(ticket);
        std::uint64_t t = ticket_.load(std::memory_order_acquire);
        while (generation_of(t) == generation) {
            const std::uint64_t first = (t >> kFrontShift) & kField, end = t & kField;
            if (first >= end) return false;
            const std::uint64_t share = (end - first + threads_ - 1) / threads_;
            const std::uint64_t claimed = front ? t + (share << kFrontShift) : t - share;
            if (ticket_.compare_exchange_weak(t, claimed, std::memory_order_acq_rel,
                                              std::memory_order_acquire)) {
                block = static_cast<long>(front ? first : end - share);
                taken = static_cast<long>(share);
                return true;
            }
        }
        return false;
    }

    void work() {
        std::uint64_t seen = 0;  // the generation of the last call this worker looked at
        for (;;) {
            std::uint64_t t = ticket_.load(std::memory_order_acquire);
            for (int spins = 0;
                 generation_of(t) == seen && !stop_.load(std::memory_order_relaxed);) {
                if (++spins < kSpins) {
                    relax();
                } else {
                    // Both sequentially consistent, as in run(): either the caller sees this
                    // sleeper and notifies, or wait() sees the new ticket and returns.
                    sleepers_.fetch_add(1);
                    ticket_.wait(t);
                    sleepers_.fetch_sub(1);
                    spins = 0;
                }
                t = ticket_.load(std::memory_order_acquire);
            }
            if (stop_.load()) return;
            seen = generation_of(t);
            long block = 0, taken = 0;
            while (claim(t, false, block, taken)) {
                for (long b = block; b < block + taken; ++b) fn_(ctx_, base_ + b);
                done_.fetch_add(taken, std::memory_order_release);
            }
        }
    }

    // One cache line each for what every claim writes (the ticket), what every finished share
    // writes (done), what the caller writes once a call (the call itself), and what is written
    // only on sleeping and stopping, so that none of them moves between the cores with another.
    alignas(64) std::atomic<std::uint64_t> ticket_{0};
    alignas(64) std::atomic<long> done_{0};
    alignas(64) void (*fn_)(void*, long) = nullptr;
    void* ctx_ = nullptr;
    long base_ = 0;
    alignas(64) std::atomic<int> sleepers_{0};
    std::atomic<bool> stop_{false};
    std::uint64_t generation_ = 0;  // the caller's own
    const std::uint64_t threads_;   // the caller and the workers
    std::vector<std::thread> workers_;
};

// One pool per calling thread (a runner's, a test's, a sweep's worker), made at its first
// parallel call with that many threads: runs on different threads never share workers, and a
// model carries no threads.
BlockPool& pool_for(int threads) {
    thread_local std::unique_ptr<BlockPool> pool;
    if (!pool || pool->threads() != threads) {
        pool.reset();
        pool = std::make_unique<BlockPool>(threads);
    }
    return *pool;
}

}  // namespace

void run_blocks(int threads, long blocks, void (*fn)(void*, long), void* ctx) {
    if (threads <= 1) {
        for (long b = 0; b < blocks; ++b) fn(ctx, b);
        return;
    }
    pool_for(threads).run(blocks, fn, ctx);
}

}  // namespace shoal
