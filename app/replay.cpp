#include "app/replay.hpp"

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/exit_codes.hpp"
#include "app/present.hpp"
#include "app/size.hpp"
#include "record/playback.hpp"
#include "record/recording.hpp"
#include "record/verify.hpp"
#include "sim/mission/mission_json.hpp"
#include "ui/remote_console.hpp"

namespace shoal {

namespace {

// Exit codes (app/exit_codes.hpp): 0 identical, 1 an error (a damaged file among them), 4 a
// sample differs or a change was refused.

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
            "  recovered: %s; readable up to byte %llu of %llu (%.0f bytes, %.1f %% lost %s); the "
            "recording ends at t = %.3f s\n",
            r->reason.c_str(), static_cast<unsigned long long>(r->readable_bytes),
            static_cast<unsigned long long>(r->file_bytes), lost,
            r->file_bytes > 0 ? 100.0 * lost / static_cast<double>(r->file_bytes) : 0.0,
            r->damage.empty() ? "after the last complete chunk" : "from the damage on",
            rec.size() > 0 ? rec.sample(rec.size() - 1).record.t : 0.0);
    }
}

// Checks what describe() reported, so that a summary never calls a damaged file fine. A file
// with its summary: everything mcap::Reader::verify checks (every chunk read back to its CRC,
// the data section's CRC, the message indexes the samples were found through, the statistics).
// A recovered file: the scan at open read every chunk up to where it stopped, each to its CRC,
// and says whether it stopped at the cut or at damage. Prints what was checked; returns "" or
// the first damage, naming the chunk or record and its offset.
std::string check(const Recording& rec) {
    const auto& file = rec.file();
    if (const auto& r = rec.recovery()) {
        if (!r->damage.empty()) return r->damage;
        std::printf(
            "  checked: every chunk up to the cut read back to its CRC (%zu chunks); nothing after "
            "byte %llu\n",
            file.chunks().size(), static_cast<unsigned long long>(r->readable_bytes));
        return "";
    }
    const auto start = std::chrono::steady_clock::now();
    const bool tty = isatty(STDERR_FILENO);
    if (tty) std::fprintf(stderr, "checking %zu chunks...", file.chunks().size());
    std::string damage;
    try {
        file.verify();
    } catch (const mcap::FormatError& e) {
        damage = e.what();
    }
    if (tty) std::fprintf(stderr, "\r%40s\r", "");
    if (!damage.empty()) return damage;
    std::printf(
        "  checked: every chunk read back to its CRC (%zu chunks), the data section's CRC, the "
        "message indexes and the statistics (%.2f s)\n",
        file.chunks().size(),
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    return "";
}

// Moves the replay console's cursor to `count` random session times, each from a cold cache
// (its chunk decompressed, the sample decoded, the snapshot published), and prints the
// distribution: what the timeline pays for a drag.
int bench_seek(const std::string& path, int count) {
    const auto open_start = std::chrono::steady_clock::now();
    Playback playback(path);
    const double open_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - open_start)
            .count();
    const Recording& rec = playback.recording();
    std::mt19937_64 rng(1);
    std::uniform_real_distribution<double> when(playback.start(), playback.end());
    std::vector<double> ms;
    double checksum = 0;
    for (int k = 0; k < count; ++k) {
        rec.drop_cache();
        const auto start = std::chrono::steady_clock::now();
        playback.seek(when(rng));
        checksum += playback.snapshot()->t;
        ms.push_back(
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count());
    }
    std::sort(ms.begin(), ms.end());
    std::printf(
        "%s: %zu samples, %zu chunks; open %.1f ms (indexes, and the history, events and metrics "
        "of every sample); seek (cold, %d random times): median %.2f ms, p95 %.2f ms, max %.2f ms "
        "(checksum %g)\n",
        path.c_str(), rec.size(), rec.file().chunks().size(), open_ms, count, ms[ms.size() / 2],
        ms[static_cast<std::size_t>(0.95 * static_cast<double>(ms.size() - 1))], ms.back(),
        checksum);
    return kExitOk;
}

// The recording in the console (a window or browsers) and behind the read-only HTTP API.
int play(const std::string& path, PresentOptions present_options) {
    const sigset_t signals = block_stop_signals();
    Playback playback(path);
    const Recording& rec = playback.recording();
    present_options.command = "shoal replay";
    present_options.timeline = &playback;
    present_options.read_only = kReplayReadOnly;
    present_options.missions_dir = std::filesystem::absolute(path).parent_path().string();
    present_options.window_title = "shoal replay: " + path;
    present_options.started = [&](const char* where) {
        std::fprintf(stderr,
                     "shoal replay: %s, %zu samples over %.1f s, %zu mission revisions, paused at "
                     "the first sample; console %s\n",
                     path.c_str(), rec.size(), playback.end() - playback.start(),
                     rec.missions().size(), where);
    };
    const std::string stopped = present(playback, present_options, signals);
    std::fprintf(stderr, "shoal replay: %s, stopping\n", stopped.c_str());
    return kExitOk;
}

}  // namespace

struct ReplayCommandLine::Options {
    CLI::App* replay = nullptr;
    std::string file;
    bool verify = false;
    std::string verify_as;
    bool no_check = false;
    int bench_seek = 0;
    PresentOptions present;
    std::string size = "1600x900";
    bool serve() const {
        return replay->count("--console") + replay->count("--headless") + replay->count("--port") >
               0;
    }
};

ReplayCommandLine::ReplayCommandLine(CLI::App& app) : options_(std::make_unique<Options>()) {
    Options& o = *options_;
    o.replay = app.add_subcommand(
        "replay",
        "read a recording (.mcap): what it holds, every chunk checked (exit 1 naming the first "
        "damaged one); with --verify, re-simulate it and compare every sample, its state hash "
        "and every recorded value; with --headless or --console, play it in the console "
        "behind the read-only HTTP API");
    o.replay->add_option("file", o.file, "recording written by run or serve --record")->required();
    o.replay->add_flag(
        "--verify", o.verify,
        "re-simulate from the recorded mission and edits; exit 0 when every sample (its state "
        "hash and every recorded value) is bit-identical, 4 naming the first sample and value "
        "that differ");
    o.replay
        ->add_option("--as", o.verify_as,
                     "with --verify: re-simulate this mission instead (a session saved as a "
                     "mission, GET /api/v1/mission/session), applying none of the recorded "
                     "edits: its timeline holds them")
        ->needs("--verify");
    o.replay->add_flag("--no-check", o.no_check,
                       "say what the file holds from its indexes alone, without reading its "
                       "chunks (the summary says it did not check them): for a long file, where "
                       "reading every chunk takes a while");
    o.replay
        ->add_option("--bench-seek", o.bench_seek,
                     "time N seeks to random times (cold cache) and exit")
        ->check(CLI::PositiveNumber);
    o.replay->add_option("--console", o.present.console, kConsoleModeHelp)
        ->transform(CLI::CheckedTransformer(console_mode_names(), CLI::ignore_case));
    o.replay->add_flag_callback(
        "--headless", [&o] { o.present.console = ConsoleMode::headless; },
        "same as --console headless: the console is served to browsers");
    o.replay
        ->add_option("--port", o.present.port,
                     "TCP port of the read-only API; 0 picks a free one (printed)")
        ->check(CLI::Range(0, 65535));
    o.replay->add_option("--listen", o.present.listen,
                         "address to listen on; other than loopback needs a token");
    o.replay->add_option("--token", o.present.token, "bearer token every API route needs")
        ->envname("SHOAL_TOKEN");
    o.replay->add_option("--compare-with", o.present.compare_with, kCompareWithHelp);
    o.replay
        ->add_option("--size", o.size,
                     "the console's size WIDTHxHEIGHT until a browser or window sets it")
        ->check(size_validator({kMinConsoleWidth, kMinConsoleHeight},
                               {kMaxConsoleWidth, kMaxConsoleHeight}))
        ->capture_default_str();
}

ReplayCommandLine::~ReplayCommandLine() = default;

std::optional<int> ReplayCommandLine::run() const {
    const Options& o = *options_;
    if (!*o.replay) return std::nullopt;
    if (o.bench_seek > 0) return bench_seek(o.file, o.bench_seek);
    if (o.serve()) {
        if (o.verify)
            throw std::runtime_error(
                "--verify re-simulates and exits; it does not go with a console");
        PresentOptions present = o.present;
        present.size = parse_size(o.size);
        return play(o.file, present);
    }
    const Recording rec(o.file);
    describe(rec);
    // A recovered file's chunks were all read at open (the scan): only a whole file's check
    // costs a read of every chunk.
    if (o.no_check && !rec.recovery()) {
        std::printf(
            "  not checked: its chunks were not read (--no-check), so damage in them is not "
            "ruled out\n");
    } else if (std::string damage = check(rec); !damage.empty()) {
        // The reader's reasons may name the file already.
        if (const std::string named = o.file + ": "; damage.rfind(named, 0) == 0)
            damage.erase(0, named.size());
        std::fprintf(stderr, "shoal: %s is damaged: %s\n", o.file.c_str(), damage.c_str());
        return kExitError;
    }
    if (!o.verify) return kExitOk;

    const auto start = std::chrono::steady_clock::now();
    const bool tty = isatty(STDERR_FILENO);
    const std::optional<Mission> as =
        o.verify_as.empty() ? std::nullopt : std::optional<Mission>(load_mission_file(o.verify_as));
    const VerifyResult v = verify_recording(
        rec,
        [&](double f) {
            if (tty) std::fprintf(stderr, "\rverifying %3d %%", static_cast<int>(100 * f));
        },
        as ? &*as : nullptr);
    if (tty) std::fprintf(stderr, "\r%20s\r", "");
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!v.problem.empty()) {
        std::printf("verify: FAILED after %zu identical samples: %s\n", v.samples,
                    v.problem.c_str());
        return kExitDiffers;
    }
    if (v.value_mismatch) {
        const ValueMismatch& m = *v.value_mismatch;
        std::string who;
        if (!m.vehicle.empty() || !m.component.empty()) {
            who = " (" + m.vehicle + (!m.vehicle.empty() && !m.component.empty() ? ", " : "") +
                  m.component + ")";
        }
        std::printf(
            "verify: FAILED: sample %zu (t = %.6g s, step %ld): %s%s differs: recorded %s, "
            "re-simulated %s; %s\n",
            m.sample, m.t, m.step, m.quantity.c_str(), who.c_str(), m.recorded.c_str(),
            m.replayed.c_str(),
            v.mismatch ? "the state hash differs too"
                       : "its state hash is the re-simulated one: the value was changed after "
                         "the run");
        return kExitDiffers;
    }
    if (v.mismatch) {
        const HashMismatch& m = *v.mismatch;
        std::printf(
            "verify: FAILED: sample %zu (t = %.6g s, step %ld): its state hash differs: recorded "
            "%s, re-simulated %s\n",
            m.sample, m.t, m.step, recording::hash_text(m.recorded).c_str(),
            m.replayed ? recording::hash_text(*m.replayed).c_str() : "(not reached)");
        return kExitDiffers;
    }
    std::printf(
        "verify: OK: %zu of %zu samples bit-identical (every recorded value and the state hash), "
        "%zu mission changes re-applied, %.2f s\n",
        v.samples, rec.size(), v.changes, wall);
    return kExitOk;
}

}  // namespace shoal
