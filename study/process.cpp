#include "study/process.hpp"

#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

extern char** environ;

namespace shoal {

namespace {
std::string describe(const std::vector<std::string>& argv) {
    std::string text;
    for (const auto& a : argv) text += (text.empty() ? "" : " ") + a;
    return text;
}
}  // namespace

int run_process(const std::vector<std::string>& argv) {
    if (argv.empty()) throw std::runtime_error("run_process: no program");
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    pid_t pid = 0;
    const int err = posix_spawn(&pid, argv[0].c_str(), nullptr, nullptr, args.data(), environ);
    if (err != 0) throw std::runtime_error("cannot start " + argv[0] + ": " + std::strerror(err));
    int status = 0;
    while (waitpid(pid, &status, 0) < 0) {
        if (errno != EINTR)
            throw std::runtime_error("waiting for " + argv[0] + ": " + std::strerror(errno));
    }
    if (WIFSIGNALED(status)) {
        throw std::runtime_error(describe(argv) + " was killed by signal " +
                                 std::to_string(WTERMSIG(status)));
    }
    return WEXITSTATUS(status);
}

void run_process_checked(const std::vector<std::string>& argv, const std::string& what) {
    const int code = run_process(argv);
    if (code != 0)
        throw std::runtime_error(what + " failed (exit " + std::to_string(code) +
                                 "): " + describe(argv));
}

}  // namespace shoal
