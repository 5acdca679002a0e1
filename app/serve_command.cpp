#include "app/serve_command.hpp"

#include <CLI/CLI.hpp>
#include <string>

#include "app/exit_codes.hpp"
#include "app/serve.hpp"
#include "app/size.hpp"
#include "sim/engine/model.hpp"
#include "sim/live/runner.hpp"
#include "ui/remote_console.hpp"

namespace shoal {

struct ServeCommandLine::Options {
    CLI::App* command = nullptr;
    ServeOptions serve;
};

ServeCommandLine::ServeCommandLine(CLI::App& app) : options_(std::make_unique<Options>()) {
    Options& o = *options_;
    o.command = app.add_subcommand(
        "serve", "run a mission live behind the HTTP API (docs/api.md) until SIGINT/SIGTERM");
    add_mission_argument(*o.command, o.serve.mission, "mission file (JSON)");
    o.command->add_option("--threads", o.serve.threads, kThreadsHelp)
        ->check(CLI::Range(1, kMaxThreads))
        ->capture_default_str();
    o.command->add_option("--port", o.serve.port, "TCP port; 0 picks a free one (printed)")
        ->check(CLI::Range(0, 65535));
    o.command->add_option("--listen", o.serve.listen,
                          "address to listen on; other than loopback needs a token");
    o.command
        ->add_option("--token", o.serve.token,
                     "bearer token every API route needs (docs/security.md)")
        ->envname("SHOAL_TOKEN");
    o.command->add_option("--token-file", o.serve.token_file,
                          "file whose first line is the token (not in ps)");
    o.command->add_option(
        "--allow-host", o.serve.allow_hosts,
        "a Host name to answer besides loopback and --listen (repeatable; * for any)");
    // The range is the Runner's to check (it throws, naming rtf and the range: exit 1).
    o.command->add_option("--rtf", o.serve.rtf, "real-time factor: " + real_time_factor_range());
    o.command->add_flag("--paused", o.serve.paused,
                        "start paused (POST /api/v1/control {\"action\":\"start\"})");
    o.command->add_option("--history", o.serve.history, "samples kept for GET /api/v1/history")
        ->check(CLI::PositiveNumber);
    o.command
        ->add_option("--missions-dir", o.serve.missions_dir,
                     "the one folder a served console opens and saves mission files in, by name "
                     "(default: the mission's folder)")
        ->check(CLI::ExistingDirectory);
    o.command->add_option("--compare-with", o.serve.compare_with, kCompareWithHelp);
    o.command->add_option(
        "--autosave", o.serve.autosave,
        "file the live mission is saved to at every accepted edit (default: in the "
        "state folder beside a copy of the mission; off: none)");
    o.command->add_flag("--resume", o.serve.resume,
                        "start from the autosaved mission of a previous serve");
    o.command->add_option("--console", o.serve.console, kConsoleModeHelp)
        ->transform(CLI::CheckedTransformer(console_mode_names(), CLI::ignore_case));
    o.command->add_flag_callback(
        "--headless", [&o] { o.serve.console = ConsoleMode::headless; },
        "same as --console headless: no window, the console is served to browsers");
    o.command->add_option(
        "--record", o.serve.record,
        "record the session to this MCAP file: missions, edits, samples (docs/recordings.md)");
    o.command->add_flag("--record-messages", o.serve.record_messages,
                        "also record every message sent and delivered");
    o.command
        ->add_option("--foxglove", o.serve.foxglove_port,
                     "also serve the run to Foxglove or Lichtblick over foxglove.websocket.v1 on "
                     "this loopback port (docs/console.md)")
        ->expected(0, 1)
        ->default_str("8765")
        ->check(CLI::Range(0, 65535));
    o.command
        ->add_option("--size", o.serve.size,
                     "the console's size WIDTHxHEIGHT until a browser or window sets it")
        ->check(size_validator({kMinConsoleWidth, kMinConsoleHeight},
                               {kMaxConsoleWidth, kMaxConsoleHeight}))
        ->capture_default_str();
}

ServeCommandLine::~ServeCommandLine() = default;

std::optional<int> ServeCommandLine::run() const {
    if (!*options_->command) return std::nullopt;
    return cmd_serve(options_->serve);
}

}  // namespace shoal
