// Child processes of the browser tests (Chromium, `shoal serve`) and the temporary directories
// they write into. A child runs in a process group of its own and dies with the test process
// (PR_SET_PDEATHSIG), so neither a failing assertion nor a CTest timeout leaves one behind.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace shoal::browser {

// mkdtemp under the system's temporary directory; removed with everything in it.
class TemporaryDirectory {
  public:
    explicit TemporaryDirectory(const std::string& prefix);
    ~TemporaryDirectory();
    TemporaryDirectory(const TemporaryDirectory&) = delete;
    TemporaryDirectory& operator=(const TemporaryDirectory&) = delete;

    const std::filesystem::path& path() const { return path_; }

  private:
    std::filesystem::path path_;
};

// The whole contents of a file, or "" when it cannot be read.
std::string read_text_file(const std::filesystem::path& path);

struct ChildOptions {
    std::vector<std::string> argv;  // argv[0] is the executable's path
    std::filesystem::path stdout_path, stderr_path;
    std::filesystem::path working_directory;  // empty: the test's
    // Variables set or replaced in the child's copy of the test's environment.
    std::vector<std::pair<std::string, std::string>> environment;
    // Descriptors the child gets beside its standard ones: {descriptor here, number in the child}.
    std::vector<std::pair<int, int>> descriptors;
};

class ChildProcess {
  public:
    // Throws std::runtime_error when the executable cannot be run.
    explicit ChildProcess(const ChildOptions& options);
    ~ChildProcess();  // kills the process group and reaps the child
    ChildProcess(const ChildProcess&) = delete;
    ChildProcess& operator=(const ChildProcess&) = delete;

    pid_t pid() const { return pid_; }
    bool running();
    // SIGTERM, then SIGKILL to the group after `grace`; the exit status as waitpid gives it.
    int terminate(std::chrono::milliseconds grace);
    // SIGKILL to the whole group (once), then reaps.
    void kill();

  private:
    bool reap(std::chrono::milliseconds timeout);

    pid_t pid_ = -1;
    int status_ = 0;
    bool reaped_ = false;
    bool group_killed_ = false;
};

}  // namespace shoal::browser
