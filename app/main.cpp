// shoal: the command line. Each subcommand's options and action live with it: `run`, `bounds`,
// `validate`, `mission-docs` (app/run_command.cpp), `compare` (app/compare_command.cpp), `serve`
// (app/serve_command.cpp, app/serve.cpp), `snapshot` and `console` (app/console.cpp), `sweep`
// (app/sweep.cpp), `replay` (app/replay.cpp) and `export` (app/export_command.cpp). Here: parsing,
// and what every subcommand's failure becomes (app/exit_codes.hpp).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "app/compare_command.hpp"
#include "app/console.hpp"
#include "app/exit_codes.hpp"
#include "app/export_command.hpp"
#include "app/replay.hpp"
#include "app/run_command.hpp"
#include "app/serve_command.hpp"
#include "app/sweep.hpp"
#include "sim/mission/mission_json.hpp"

int main(int argc, char** argv) {
    CLI::App app{"shoal: a mission console for multi-AUV formations"};
    app.set_version_flag("--version", SHOAL_VERSION);
    app.require_subcommand(1);
    const shoal::RunCommandLine run_commands(app);          // run, bounds, validate, mission-docs
    const shoal::CompareCommandLine compare_command(app);   // compare
    const shoal::ServeCommandLine serve_command(app);       // serve
    const shoal::ConsoleCommandLine console_commands(app);  // snapshot, console
    const shoal::SweepCommandLine sweep_commands(app);      // sweep, sweep merge
    const shoal::ReplayCommandLine replay_command(app);     // replay
    const shoal::ExportCommandLine export_command(app);     // export

    CLI11_PARSE(app, argc, argv);
    try {
        for (const auto code : {run_commands.run(), compare_command.run(), serve_command.run(),
                                console_commands.run(), sweep_commands.run(), replay_command.run(),
                                export_command.run()}) {
            if (code) return *code;
        }
    } catch (const shoal::MissionError& e) {
        std::fprintf(stderr, "shoal: invalid mission: %s\n", e.what());
        return shoal::kExitInvalidMission;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "shoal: %s\n", e.what());
        return shoal::kExitError;
    }
    return shoal::kExitError;
}
