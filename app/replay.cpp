#include "app/replay.hpp"

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "record/recording.hpp"
#include "record/verify.hpp"

namespace shoal {

namespace {

// Exit codes (as main's): 0 identical, 1 an error, 4 a hash differs or a change was refused.
constexpr int kExitOk = 0;
constexpr int kExitDiffers = 4;

double seconds(std::uint64_t ns) {
    return static_cast<double>(ns) * 1e-9;
}

void describe(const Recording& rec) {
    const auto& file = rec.file();
    std::printf(
        "%s: %zu samples, session time %.3f to %.3f s, %zu mission revisions, %zu chunks (%s)\n",
        rec.path().c_str(), rec.size(), seconds(rec.start_time()), seconds(rec.end_time()),
        rec.missions().size(), file.chunks().size(), std::string(file.library()).c_str());
    for (const auto& m : rec.missions()) {
        std::printf("  revision %llu: %s at t = %g s, step %ld ('%s', %zu followers)\n",
                    static_cast<unsigned long long>(m.revision),
                    std::string(recording::change_name(m.change)).c_str(), m.t, m.step,
                    m.mission.name.c_str(), m.mission.vehicles.followers.size());
    }
    if (const long dropped = rec.dropped_samples(); dropped > 0) {
        std::printf("  %ld samples were dropped while recording (the recorder's queue was full)\n",
                    dropped);
    }
    if (const auto& r = rec.recovery()) {
        const double lost = static_cast<double>(r->file_bytes - r->readable_bytes);
        std::printf(
            "  recovered: %s; readable up to byte %llu of %llu (%.0f bytes, %.1f %% lost after the "
            "last "
            "complete chunk); the recording ends at t = %.3f s\n",
            r->reason.c_str(), static_cast<unsigned long long>(r->readable_bytes),
            static_cast<unsigned long long>(r->file_bytes), lost,
            r->file_bytes > 0 ? 100.0 * lost / static_cast<double>(r->file_bytes) : 0.0,
            rec.size() > 0 ? rec.sample(rec.size() - 1).record.t : 0.0);
    }
}

// Seeks to `count` random session times, each from a cold cache (its chunk decompressed and
// the sample decoded), and prints the distribution: what the timeline pays for a drag.
int bench_seek(const std::string& path, int count) {
    const auto open_start = std::chrono::steady_clock::now();
    const Recording rec(path);
    const double open_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - open_start)
            .count();
    if (rec.size() == 0) throw std::runtime_error(path + " holds no samples");
    std::mt19937_64 rng(1);
    std::uniform_int_distribution<std::uint64_t> when(rec.start_time(), rec.end_time());
    std::vector<double> ms;
    double checksum = 0;
    for (int k = 0; k < count; ++k) {
        rec.drop_cache();
        const auto start = std::chrono::steady_clock::now();
        const recording::Sample s = rec.sample(rec.sample_index_at(when(rng)));
        ms.push_back(
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count());
        checksum += s.record.t;
    }
    std::sort(ms.begin(), ms.end());
    std::printf(
        "%s: %zu samples, %zu chunks; open %.1f ms; seek (cold, %d random times): median %.2f ms, "
        "p95 %.2f "
        "ms, max %.2f ms (checksum %g)\n",
        path.c_str(), rec.size(), rec.file().chunks().size(), open_ms, count, ms[ms.size() / 2],
        ms[static_cast<std::size_t>(0.95 * static_cast<double>(ms.size() - 1))], ms.back(),
        checksum);
    return kExitOk;
}

}  // namespace

struct ReplayCommandLine::Options {
    CLI::App* replay = nullptr;
    std::string file;
    bool verify = false;
    int bench_seek = 0;
};

ReplayCommandLine::ReplayCommandLine(CLI::App& app) : options_(std::make_unique<Options>()) {
    Options& o = *options_;
    o.replay = app.add_subcommand(
        "replay",
        "read a recording (.mcap): what it holds, and with --verify, re-simulate it "
        "and compare the state hash at every sample");
    o.replay->add_option("file", o.file, "recording written by run or serve --record")->required();
    o.replay->add_flag(
        "--verify", o.verify,
        "re-simulate from the recorded mission and edits; exit 0 when every sample's state hash is "
        "identical, 4 naming the first that differs");
    o.replay->add_option("--bench-seek", o.bench_seek, "time N seeks to random times (cold cache) and exit")
        ->check(CLI::PositiveNumber);
}

ReplayCommandLine::~ReplayCommandLine() = default;

std::optional<int> ReplayCommandLine::run() const {
    const Options& o = *options_;
    if (!*o.replay) return std::nullopt;
    if (o.bench_seek > 0) return bench_seek(o.file, o.bench_seek);
    const Recording rec(o.file);
    describe(rec);
    if (!o.verify) return kExitOk;

    const auto start = std::chrono::steady_clock::now();
    const bool tty = isatty(STDERR_FILENO);
    const VerifyResult v = verify_recording(rec, [&](double f) {
        if (tty) std::fprintf(stderr, "\rverifying %3d %%", static_cast<int>(100 * f));
    });
    if (tty) std::fprintf(stderr, "\r%20s\r", "");
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!v.problem.empty()) {
        std::printf("verify: FAILED after %zu identical samples: %s\n", v.samples,
                    v.problem.c_str());
        return kExitDiffers;
    }
    if (v.mismatch) {
        const HashMismatch& m = *v.mismatch;
        std::printf(
            "verify: FAILED: sample %zu (t = %.6g s, step %ld) differs: recorded %s, re-simulated "
            "%s\n",
            m.sample, m.t, m.step, recording::hash_text(m.recorded).c_str(),
            m.replayed ? recording::hash_text(*m.replayed).c_str() : "(not reached)");
        return kExitDiffers;
    }
    std::printf(
        "verify: OK: %zu of %zu samples bit-identical (state hash), %zu mission changes "
        "re-applied, %.2f s\n",
        v.samples, rec.size(), v.changes, wall);
    return kExitOk;
}

}  // namespace shoal
