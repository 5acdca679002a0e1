// `shoal serve`: loads the mission, starts the Runner and the HTTP server, prints
// "listening on URL" on stdout (scripts and tests read the port from it when --port 0), and
// waits for SIGINT or SIGTERM to stop both cleanly.
#include "app/serve.hpp"

#include <signal.h>

#include <cstdio>
#include <stdexcept>

#include "sim/mission_json.hpp"
#include "sim/runner.hpp"
#include "web/server.hpp"

namespace shoal {

int cmd_serve(const ServeOptions& options) {
    const Mission mission = load_mission_file(options.mission);

    // Blocked before any thread starts, so every thread inherits the mask and the signals wait
    // for sigwait below instead of killing the process mid-step.
    sigset_t signals;
    sigemptyset(&signals);
    sigaddset(&signals, SIGINT);
    sigaddset(&signals, SIGTERM);
    if (pthread_sigmask(SIG_BLOCK, &signals, nullptr) != 0) {
        throw std::runtime_error("cannot block SIGINT/SIGTERM");
    }

    RunnerOptions runner_options;
    runner_options.history_length = options.history;
    runner_options.rtf = options.rtf;
    runner_options.start_paused = options.paused;
    Runner runner(mission, runner_options);

    ServerOptions server_options;
    server_options.host = options.listen;
    server_options.port = options.port;
    server_options.token = options.token;
    HttpServer server(runner, server_options);

    std::fprintf(stderr, "shoal serve: mission '%s' (%zu followers), %s, rtf %g%s\n",
                 mission.name.c_str(), mission.vehicles.followers.size(),
                 options.paused ? "paused" : "running", options.rtf,
                 options.token.empty() ? "" : ", bearer token required for changes");
    std::printf("listening on %s\n", server.url().c_str());
    std::fflush(stdout);

    int received = 0;
    sigwait(&signals, &received);
    std::fprintf(stderr, "shoal serve: %s, stopping\n", received == SIGINT ? "SIGINT" : "SIGTERM");
    server.stop();
    return 0;
}

}  // namespace shoal
