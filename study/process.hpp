// Runs a helper program (the matplotlib scripts) as a child process with an argument vector:
// no shell, so a path holding quotes, spaces or `$(...)` is passed as one argument, verbatim.
#pragma once

#include <string>
#include <vector>

namespace shoal {

// Spawns argv[0] (an absolute path) with argv, waits, and returns its exit status (0-255).
// Throws std::runtime_error if it cannot be started or is killed by a signal.
int run_process(const std::vector<std::string>& argv);

// run_process, and a std::runtime_error naming `what` and the command when it fails.
void run_process_checked(const std::vector<std::string>& argv, const std::string& what);

}  // namespace shoal
