// "No allocation per step", proved: this executable replaces malloc and its kin (glibc exports
// the __libc_ entry points they forward to) and counts every call made while counting is on,
// on any thread. Eigen allocates through malloc, the standard library through operator new,
// which also ends in malloc. An executable of its own, so that no other test runs with the
// replacement.
#include <gtest/gtest.h>
#include <malloc.h>

#include <atomic>
#include <cstdlib>

#include "bench/fleet.hpp"
#include "sim/engine/world.hpp"
#include "sim/mission/mission_json.hpp"
#include "sim/report/metrics.hpp"

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
}

namespace {
std::atomic<bool> counting{false};
std::atomic<long> allocations{0};
void count() {
    if (counting.load(std::memory_order_relaxed))
        allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

extern "C" {
void* malloc(std::size_t n) {
    count();
    return __libc_malloc(n);
}
void* calloc(std::size_t k, std::size_t n) {
    count();
    return __libc_calloc(k, n);
}
void* realloc(void* p, std::size_t n) {
    count();
    return __libc_realloc(p, n);
}
void* memalign(std::size_t a, std::size_t n) {
    count();
    return __libc_memalign(a, n);
}
void* aligned_alloc(std::size_t a, std::size_t n) {
    count();
    return __libc_memalign(a, n);
}
int posix_memalign(void** out, std::size_t a, std::size_t n) {
    count();
    *out = __libc_memalign(a, n);
    return *out ? 0 : 12;  // ENOMEM
}
}

namespace shoal {
namespace {

Mission load(const std::string& name) {
    return load_mission_file(std::string(SHOAL_SOURCE_DIR) + "/missions/" + name + ".json");
}

// Steps `warm` steps (rings and scratch grow to what the run needs), then counts the
// allocations of the next thousand steps.
long allocations_per_thousand_steps(const Mission& mission, int threads, long warm,
                                    int dense_coupling_limit = kMaxDenseFollowers) {
    const auto model = make_model(mission, threads, dense_coupling_limit);
    WorldState s = make_world(*model);
    while (s.step < warm && s.status == RunStatus::running) step(*model, s);
    EXPECT_EQ(s.status, RunStatus::running) << s.divergence.describe(*model);
    allocations = 0;
    counting = true;
    for (int k = 0; k < 1000; ++k) step(*model, s);
    counting = false;
    EXPECT_EQ(s.status, RunStatus::running) << s.divergence.describe(*model);
    return allocations.load();
}

TEST(NoAllocation, CountingSeesAllocations) {
    counting = true;
    allocations = 0;
    Eigen::ArrayXd* x = new Eigen::ArrayXd(Eigen::ArrayXd::Zero(1000));
    counting = false;
    EXPECT_GE(allocations.load(), 2) << "operator new and Eigen's buffer";
    delete x;
}

TEST(NoAllocation, PaperMissionStepsAllocateNothing) {
    EXPECT_EQ(allocations_per_thousand_steps(load("paper"), 1, 1000), 0);
    EXPECT_EQ(allocations_per_thousand_steps(load("paper-topology-b-noise"), 1, 1000), 0);
}

TEST(NoAllocation, PaperCouplingStepsAllocateNothing) {
    // The literal mission diverges within its first steps, and the delayed (L+R)^-1 mixing of
    // the practical one within seconds (docs/scenario.md section 9): its coupling with a one-step
    // delay.
    Mission m = load("paper");
    m.controller.coupling = Coupling::paper;
    m.channel.delay.model = DelaySpec::Model::constant;
    m.channel.delay.value = 0.0;
    EXPECT_EQ(allocations_per_thousand_steps(m, 1, 200), 0);
    // The broadcast form (a fleet beyond kMaxDenseFollowers): its solve works in place.
    EXPECT_EQ(allocations_per_thousand_steps(m, 1, 200, 0), 0);
}

TEST(NoAllocation, FleetOnTwoThreadsAllocatesNothing) {
    Mission fleet = make_ring_fleet(200, 10);
    fleet.time.end = 30.0;
    EXPECT_EQ(allocations_per_thousand_steps(fleet, 2, 500), 0);
}

}  // namespace
}  // namespace shoal
