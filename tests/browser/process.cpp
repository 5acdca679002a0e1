#include "tests/browser/process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace shoal::browser {

TemporaryDirectory::TemporaryDirectory(const std::string& prefix) {
    std::string pattern = (std::filesystem::temp_directory_path() / (prefix + "-XXXXXX")).string();
    if (!mkdtemp(pattern.data()))
        throw std::runtime_error("mkdtemp " + pattern + ": " + std::strerror(errno));
    path_ = pattern;
}

TemporaryDirectory::~TemporaryDirectory() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
}

std::string read_text_file(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

namespace {

constexpr std::size_t kMaxDescriptors = 16;  // the child's, standard output and error included

int open_for_writing(const std::filesystem::path& path) {
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0)
        throw std::runtime_error("cannot create " + path.string() + ": " + std::strerror(errno));
    return fd;
}

// Between fork and exec only async-signal-safe calls: every failure reports errno through
// `report` (close-on-exec, so the parent reads EOF when exec succeeds) and exits.
[[noreturn]] void exec_child(char* const* argv, char* const* environment,
                             const std::vector<std::pair<int, int>>& descriptors,
                             const char* working_directory, int report, pid_t parent) {
    const auto fail = [report] {
        const int error = errno;
        [[maybe_unused]] const ssize_t written = ::write(report, &error, sizeof error);
        _exit(127);
    };
    ::setpgid(0, 0);
    if (::prctl(PR_SET_PDEATHSIG, SIGKILL) != 0) fail();
    if (::getppid() != parent) _exit(127);  // the test process died before prctl took effect
    // Every source goes above any target number first, so that no dup2 overwrites a source.
    constexpr int kHigh = 100;
    int moved[kMaxDescriptors];
    const std::size_t count = descriptors.size();
    for (std::size_t i = 0; i < count; ++i) {
        moved[i] = ::fcntl(descriptors[i].first, F_DUPFD_CLOEXEC, kHigh);
        if (moved[i] < 0) fail();
    }
    // Nothing the test process has open leaks into the child but what it was given.
    ::close_range(3, ~0U, CLOSE_RANGE_CLOEXEC);
    for (std::size_t i = 0; i < count; ++i) {
        if (::dup2(moved[i], descriptors[i].second) < 0) fail();
    }
    if (*working_directory && ::chdir(working_directory) != 0) fail();
    ::execve(argv[0], argv, environment);
    fail();
    _exit(127);
}

}  // namespace

ChildProcess::ChildProcess(const ChildOptions& options) {
    if (options.argv.empty()) throw std::invalid_argument("ChildProcess: no argv");
    if (options.descriptors.size() + 2 > kMaxDescriptors)
        throw std::invalid_argument("ChildProcess: too many descriptors");
    std::vector<char*> argv;
    for (const std::string& a : options.argv) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    std::vector<std::string> variables;
    for (char** v = environ; *v; ++v) {
        const std::string variable = *v;
        const std::string name = variable.substr(0, variable.find('='));
        if (std::none_of(options.environment.begin(), options.environment.end(),
                         [&](const auto& set) { return set.first == name; })) {
            variables.push_back(variable);
        }
    }
    for (const auto& [name, value] : options.environment) variables.push_back(name + "=" + value);
    std::vector<char*> environment;
    for (std::string& v : variables) environment.push_back(v.data());
    environment.push_back(nullptr);

    const int out = open_for_writing(options.stdout_path);
    const int err = open_for_writing(options.stderr_path);
    std::vector<std::pair<int, int>> descriptors = options.descriptors;
    descriptors.emplace_back(out, 1);
    descriptors.emplace_back(err, 2);
    int report[2];
    if (::pipe2(report, O_CLOEXEC) != 0) {
        ::close(out), ::close(err);
        throw std::runtime_error(std::string("pipe2: ") + std::strerror(errno));
    }
    const pid_t parent = ::getpid();
    pid_ = ::fork();
    if (pid_ == 0) {
        ::close(report[0]);
        exec_child(argv.data(), environment.data(), descriptors, options.working_directory.c_str(),
                   report[1], parent);
    }
    const int fork_error = errno;
    ::close(report[1]), ::close(out), ::close(err);
    if (pid_ < 0) {
        ::close(report[0]);
        throw std::runtime_error(std::string("fork: ") + std::strerror(fork_error));
    }
    ::setpgid(pid_, pid_);  // also here: the child may not have run yet when we signal its group
    int exec_error = 0;
    ssize_t got;
    do {
        got = ::read(report[0], &exec_error, sizeof exec_error);
    } while (got < 0 && errno == EINTR);
    ::close(report[0]);
    if (got > 0) {
        reap(std::chrono::seconds(5));
        throw std::runtime_error("cannot run " + options.argv[0] + ": " +
                                 std::strerror(exec_error));
    }
}

ChildProcess::~ChildProcess() {
    kill();
}

bool ChildProcess::reap(std::chrono::milliseconds timeout) {
    if (reaped_) return true;
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
        const pid_t r = ::waitpid(pid_, &status_, WNOHANG);
        if (r == pid_ || (r < 0 && errno == ECHILD)) {
            reaped_ = true;
            return true;
        }
        if (std::chrono::steady_clock::now() >= deadline) return false;
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
}

bool ChildProcess::running() {
    return !reap(std::chrono::milliseconds(0));
}

int ChildProcess::terminate(std::chrono::milliseconds grace) {
    if (!reaped_) {
        ::kill(pid_, SIGTERM);
        reap(grace);
    }
    kill();  // after the grace, or whatever it started and left behind
    return status_;
}

void ChildProcess::kill() {
    if (!group_killed_) {
        ::kill(-pid_, SIGKILL);
        group_killed_ = true;
    }
    reap(std::chrono::seconds(10));
}

}  // namespace shoal::browser
