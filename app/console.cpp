#include "app/console.hpp"

#include <imgui.h>
#include <sys/resource.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "app/exit_codes.hpp"
#include "app/mission_argument.hpp"
#include "app/size.hpp"
#include "app/snapshot_compare.hpp"
#include "record/playback.hpp"
#include "record/recording_overlay.hpp"
#include "sim/live/runner.hpp"
#include "sim/mission/mission_json.hpp"
#include "sim/mission/number_text.hpp"
#include "sim/report/metrics.hpp"
#include "ui/commands.hpp"
#include "ui/console.hpp"
#include "ui/platform/image_compare.hpp"
#include "ui/platform/offscreen.hpp"
#include "ui/platform/window.hpp"

namespace shoal {

namespace {

// CPU time of the whole process (every thread: llvmpipe's rasteriser threads, the runner), s.
double process_cpu_seconds() {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
           1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

double percentile(std::vector<double> v, double q) {
    std::sort(v.begin(), v.end());
    return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

// Steps a paused runner to `seconds` (or until the run diverges or finishes on the way).
void run_to(Runner& runner, const Mission& mission, double seconds) {
    long steps = std::lround(seconds / mission.time.step);
    while (steps > 0 && runner.snapshot()->status == RunStatus::running) {
        const long chunk = std::min(steps, kMaxStepsPerCommand);
        const CommandResult r = runner.run_command(command::Step{false, chunk});
        if (!r.ok())
            throw std::runtime_error("stepping to t = " + std::to_string(seconds) +
                                     " s: " + r.message);
        steps -= chunk;
    }
}

}  // namespace

struct ConsoleCommandLine::Options {
    CLI::App* snapshot = nullptr;
    CLI::App* console = nullptr;
    MissionArgument mission;
    double at = 0.0;
    std::string out = "console.png";
    std::string size = "1600x900";
    std::string panel;
    std::string compare, diff;
    std::string compare_with;  // a run for the plots to compare with
    double tolerance = kDefaultTolerance;
    int tile = kDefaultTile;
    bool bench = false;
    long frames = 0;
    bool start = false;

    int snapshot_command() const;
    int console_command() const;
};

ConsoleCommandLine::ConsoleCommandLine(CLI::App& app) : options_(std::make_unique<Options>()) {
    Options& o = *options_;
    std::vector<std::string> names;
    for (const PanelInfo& p : panels()) names.emplace_back(p.name);

    o.snapshot = app.add_subcommand(
        "snapshot", "run a mission to a time and draw the console to a PNG (off-screen, OSMesa)");
    add_mission_argument(
        *o.snapshot, o.mission,
        "mission file (JSON), or a recording (.mcap): its console at session time --at");
    // Said as a time: CLI::NonNegativeNumber's message quotes its range up to DBL_MAX.
    const CLI::Validator time_check(
        [](const std::string& text) {
            double t = 0;
            std::size_t used = 0;
            try {
                t = std::stod(text, &used);
            } catch (const std::exception&) {
            }
            return used == text.size() && std::isfinite(t) && t >= 0
                       ? std::string()
                       : "must be a time in s, 0 or more, got " + text;
        },
        "SECONDS");
    o.snapshot->add_option("--at", o.at, "simulated time to run to (a recording: session time), s")
        ->check(time_check);
    o.snapshot->add_option("--out", o.out, "PNG to write")->capture_default_str();
    o.snapshot->add_option("--size", o.size, "image size WIDTHxHEIGHT")
        ->check(size_validator({200, 150}, {8192, 8192}))
        ->capture_default_str();
    o.snapshot->add_option("--panel", o.panel, "draw this panel alone")
        ->check(CLI::IsMember(names));
    o.snapshot
        ->add_option("--compare", o.compare,
                     "compare with this PNG instead of writing --out (unless --out is given): exit "
                     "0 within --tolerance, 5 beyond it, naming the panels that differ")
        ->check(CLI::ExistingFile);
    o.snapshot
        ->add_option("--tolerance", o.tolerance,
                     "--compare: the largest difference of a tile's mean colour, per channel, of "
                     "255")
        ->check(CLI::Range(0.0, 255.0))
        ->capture_default_str();
    o.snapshot->add_option("--tile", o.tile, "--compare: the tiles' side, px")
        ->check(CLI::Range(1, 512))
        ->capture_default_str();
    o.snapshot->add_option("--diff", o.diff,
                           "--compare: write the diff image here (default: GOLDEN-diff.png in the "
                           "working directory, when it differs)");
    o.snapshot->add_option("--compare-with", o.compare_with,
                           "a recording (.mcap) or a `shoal run --out` folder for the plots to "
                           "compare with, drawn dashed (docs/console.md, \"Compare runs\")");
    o.snapshot->add_flag("--bench", o.bench,
                         "time off-screen frames with the mission running (real time) instead");
    o.snapshot->add_option("--frames", o.frames, "frames timed by --bench (default 200)")
        ->check(CLI::PositiveNumber);
    o.snapshot->get_option("--compare")->excludes("--bench");

    o.console = app.add_subcommand("console", "open the mission console in a window (GLFW)");
    add_mission_argument(*o.console, o.mission, "mission file (JSON)");
    o.console->add_option("--size", o.size, "window size WIDTHxHEIGHT")
        ->check(size_validator({200, 150}, {8192, 8192}))
        ->capture_default_str();
    o.console
        ->add_option("--frames", o.frames, "close after this many frames and print the frame times")
        ->check(CLI::PositiveNumber);
    o.console->add_flag("--start", o.start,
                        "start the run at once (otherwise it waits, paused, for Start)");
}

ConsoleCommandLine::~ConsoleCommandLine() = default;

std::optional<int> ConsoleCommandLine::run() const {
    if (*options_->snapshot) return options_->snapshot_command();
    if (*options_->console) return options_->console_command();
    return std::nullopt;
}

int ConsoleCommandLine::Options::snapshot_command() const {
    // A recording (.mcap) is drawn as `shoal replay` shows it, its cursor at session time --at.
    const bool recording = mission.path.ends_with(".mcap");
    if (recording && !mission.sets.empty()) {
        throw std::runtime_error("--set changes a mission file; " + mission.path +
                                 " is a recording, which replays as it was recorded");
    }
    const Size s = parse_size(size);
    std::unique_ptr<Runner> runner_owned;
    std::unique_ptr<Playback> playback;
    if (recording) {
        playback = std::make_unique<Playback>(mission.path);
        if (at > playback->end()) {
            throw std::runtime_error("--at " + format_number(at) +
                                     " s is beyond the recording's end, t = " +
                                     format_number(playback->end()) + " s (" + mission.path + ")");
        }
        playback->seek(at);
    } else {
        const Mission m = mission.load();
        RunnerOptions runner_options;
        runner_options.start_paused = true;
        runner_owned = std::make_unique<Runner>(m, runner_options);
        run_to(*runner_owned, m, at);
    }
    RunSource& runner = recording ? static_cast<RunSource&>(*playback) : *runner_owned;
    RunnerCommands commands(runner);
    ConsoleOptions console_options;
    // The file's name alone: the same mission gives the same pixels however its path is spelled,
    // and the picture is the served console's, which shows names in its missions folder.
    console_options.mission_path =
        recording ? "" : std::filesystem::path(mission.path).filename().string();
    console_options.only = find_panel(panel);
    console_options.timeline = playback.get();
    CompareSlot compare_slot(read_recording_overlay, std::nullopt);
    if (!compare_with.empty()) {
        try {
            compare_slot.load_path(compare_with, runner.snapshot()->names);
        } catch (const OverlayRefused& e) {
            throw std::runtime_error(std::string("--compare-with: ") + e.what());
        }
        console_options.compare = &compare_slot;
    }
    Console console(runner, commands, console_options);

    if (!bench) {
        const Image image = render_offscreen(console, s.width, s.height);
        const bool write = compare.empty() || snapshot->get_option("--out")->count() > 0;
        if (write) write_png(image, out);
        const auto snap = runner.snapshot();
        std::printf("%s: console at t = %.2f s (%s), %dx%d%s%s\n", write ? out.c_str() : "snapshot",
                    snap->t, status_name(snap->status).c_str(), s.width, s.height,
                    panel.empty() ? "" : ", panel ", panel.c_str());
        if (compare.empty()) return kExitOk;
        SnapshotCompare c;
        c.golden = compare;
        c.tolerance = tolerance;
        c.tile = tile;
        c.diff = diff;
        c.only = console_options.only;
        c.timeline = recording;
        return compare_snapshot(image, c);
    }

    // The console as an operator sees it: the mission running in real time while frames are drawn.
    OffscreenRenderer renderer(s.width, s.height);
    for (int k = 0; k < 5; ++k) renderer.frame(console);  // fonts, layout, first history pull
    runner.run_command(command::Start{});
    const long count = frames > 0 ? frames : 200;
    std::vector<double> draw_ms, total_ms;
    const double cpu_start = process_cpu_seconds();
    for (long k = 0; k < count; ++k) {
        const auto t0 = std::chrono::steady_clock::now();
        renderer.frame(console);
        const auto t1 = std::chrono::steady_clock::now();
        renderer.read();  // reading the image back is part of what a frame costs
        const auto t2 = std::chrono::steady_clock::now();
        draw_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
        total_ms.push_back(std::chrono::duration<double, std::milli>(t2 - t0).count());
    }
    const double cpu_ms = 1e3 * (process_cpu_seconds() - cpu_start) / static_cast<double>(count);
    const auto snap = runner.snapshot();
    double mean = 0;
    for (const double t : total_ms) mean += t / static_cast<double>(total_ms.size());
    std::printf("off-screen %dx%d, %ld frames, t = %.1f -> %.1f s simulated\n", s.width, s.height,
                count, at, snap->t);
    std::printf(
        "  frame (draw + rasterise + read back): mean %.2f ms, median %.2f ms, p95 %.2f ms\n", mean,
        percentile(total_ms, 0.5), percentile(total_ms, 0.95));
    std::printf("  of which up to the read-back:         median %.2f ms, p95 %.2f ms\n",
                percentile(draw_ms, 0.5), percentile(draw_ms, 0.95));
    std::printf(
        "  CPU time per frame, all threads:      %.2f ms (a busy machine inflates the wall time, "
        "not this)\n",
        cpu_ms);
    const ImGuiIO& io = ImGui::GetIO();  // the renderer's context, current after its frames
    std::printf("  last frame: %d vertices, %d indices, %d windows\n", io.MetricsRenderVertices,
                io.MetricsRenderIndices, io.MetricsRenderWindows);
    return kExitOk;
}

int ConsoleCommandLine::Options::console_command() const {
    const Mission m = mission.load();
    const Size s = parse_size(size);
    RunnerOptions runner_options;
    runner_options.start_paused = !start;
    Runner runner(m, runner_options);
    RunnerCommands commands(runner);
    ConsoleOptions console_options;
    console_options.mission_path = mission.path;
    Console console(runner, commands, console_options);
    WindowOptions window;
    window.title = "shoal console: " + m.name;
    window.width = s.width;
    window.height = s.height;
    window.max_frames = frames;
    window.vsync = frames == 0;  // timed runs measure the frame, not the display's refresh
    try {
        const WindowStats stats = run_window(console, window);
        if (frames > 0) {
            std::printf(
                "window %dx%d, %ld frames: mean %.2f ms, median %.2f ms, p95 %.2f ms per frame\n",
                s.width, s.height, stats.frames, stats.mean_ms, stats.p50_ms, stats.p95_ms);
        }
    } catch (const NoDisplay& e) {
        std::fprintf(stderr,
                     "shoal console: there is no display to open a window on (%s).\n"
                     "Without one, `shoal snapshot %s --at SECONDS --out console.png` draws the "
                     "console to a PNG.\n",
                     e.what(), mission.path.c_str());
        return kExitError;
    }
    return kExitOk;
}

}  // namespace shoal
