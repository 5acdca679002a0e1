// The `shoal` binary run as a real process by the command line's tests: its exit code, stdout
// and stderr, with an optional time limit.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "tests/support/temp_dir.hpp"

namespace shoal {

// `s` as one shell word.
inline std::string quote(const std::string& s) {
    std::string q = "'";
    for (char c : s) {
        if (c == '\'') {
            q += "'\\''";
        } else {
            q += c;
        }
    }
    return q + "'";
}

inline std::string read_text(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream o;
    o << in.rdbuf();
    return o.str();
}

struct Result {
    int exit_code = -1;
    std::string out, err;
};

// Runs `shoal ARGS` (ARGS already quoted), capturing stdout and stderr separately in `dir`; with
// a timeout, stopped after that many seconds (exit 124: it hung).
inline Result run_shoal(const TempDir& dir, const std::string& args, int timeout_seconds = 0) {
    const std::filesystem::path out = dir.path() / "stdout.txt", err = dir.path() / "stderr.txt";
    const std::string limit =
        timeout_seconds > 0 ? "timeout " + std::to_string(timeout_seconds) + " " : "";
    const std::string cmd = limit + quote(SHOAL_BINARY) + " " + args + " >" + quote(out.string()) +
                            " 2>" + quote(err.string()) + " </dev/null";
    const int status = std::system(cmd.c_str());
    Result r;
    if (status != -1 && WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
    r.out = read_text(out);
    r.err = read_text(err);
    return r;
}

}  // namespace shoal
