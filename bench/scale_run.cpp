// One scale benchmark point (scripts/bench-scale.sh runs one per process, so that each reports
// its own peak memory): steps a fleet (or the paper mission) for a given simulated time on a
// given number of threads, with the metrics accumulated as `shoal run` does, and prints
//   followers threads simulated_s wall_s real_time_factor us_per_follower_step peak_MiB cpu_s
// (cpu_s: the process's user + system time while stepping, all threads: on a loaded machine
// wall_s / cpu_s shows how much of the wall time was spent waiting for a core).
// Usage: shoal_bench_scale FOLLOWERS|paper|MISSION.json THREADS SECONDS
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "bench/fleet.hpp"
#include "sim/engine/world.hpp"
#include "sim/report/metrics.hpp"

namespace {
double peak_mib() {  // VmHWM: the resident set's high-water mark
    std::ifstream status("/proc/self/status");
    std::string key;
    while (status >> key) {
        if (key == "VmHWM:") {
            double kib = 0;
            status >> kib;
            return kib / 1024.0;
        }
    }
    return 0.0;
}
double cpu_seconds() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
           1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}
}  // namespace

int main(int argc, char** argv) {
    if (argc != 4) {
        std::fprintf(stderr, "usage: %s FOLLOWERS|paper|MISSION.json THREADS SECONDS\n", argv[0]);
        return 1;
    }
    const std::string what = argv[1];
    const int threads = std::atoi(argv[2]);
    const double seconds = std::atof(argv[3]);
    shoal::Mission mission;
    if (what == "paper") {
        mission = shoal::load_mission_file(std::string(SHOAL_SOURCE_DIR) + "/missions/paper.json");
    } else if (what.size() > 5 && what.substr(what.size() - 5) == ".json") {
        mission = shoal::load_mission_file(what);
    } else {
        mission = shoal::make_ring_fleet(std::atoi(what.c_str()), 10);
    }
    mission.time.end = seconds;
    const auto model = shoal::make_model(mission, threads);
    shoal::WorldState state = shoal::make_world(*model);
    shoal::MetricsAccumulator metrics(*model);
    const double cpu_start = cpu_seconds();
    const auto start = std::chrono::steady_clock::now();
    while (state.status == shoal::RunStatus::running) {
        shoal::step(*model, state);
        if (state.sampled) metrics.add(state.sample);
    }
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double cpu = cpu_seconds() - cpu_start;
    if (state.status != shoal::RunStatus::finished) {
        std::fprintf(stderr, "%s\n", state.divergence.describe(*model).c_str());
        return 2;
    }
    const double follower_steps = double(model->n) * double(state.step);
    std::printf("%d %d %.2f %.4f %.2f %.4f %.1f %.4f\n", model->n, threads, state.t, wall,
                state.t / wall, 1e6 * wall / follower_steps, peak_mib(), cpu);
    return 0;
}
