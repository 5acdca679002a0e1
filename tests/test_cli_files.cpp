// The command line's files, through the real binary: what it writes refuses a target that is not
// a regular file (a FIFO would block a plain open for good, a device would be replaced by a
// rename), and `serve` names a bad autosave and cleans up after a killed predecessor.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/support/temp_dir.hpp"

namespace {

namespace fs = std::filesystem;

using shoal::TempDir;

struct Ran {
    int code = -1;
    std::string output;  // stdout and stderr
};

// Runs `shoal ARGS` with a time limit (timeout's 124 says it hung).
Ran shoal(const std::string& args, int seconds = 30) {
    const std::string command =
        "timeout -s KILL " + std::to_string(seconds) + " " SHOAL_BINARY " " + args + " 2>&1";
    Ran r;
    FILE* pipe = ::popen(command.c_str(), "r");
    if (pipe == nullptr) return r;
    char buffer[4096];
    for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;)
        r.output.append(buffer, n);
    const int status = ::pclose(pipe);
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return r;
}

const std::string kPaper = SHOAL_SOURCE_DIR "/missions/paper.json";

TEST(CommandLineFiles, RunOutRefusesAFifoInsteadOfWaitingOnIt) {
    TempDir d("shoal-cli-files");
    ASSERT_EQ(::mkfifo((d.path() / "timeseries.csv").c_str(), 0600), 0);
    const Ran r = shoal("run " + kPaper + " --t-end 1 --out " + d.path().string());
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_NE(r.output.find("timeseries.csv: it is a FIFO; shoal writes only regular files"),
              std::string::npos)
        << r.output;
}

TEST(CommandLineFiles, ServeRefusesAnAutosaveThatIsADevice) {
    const Ran r = shoal("serve " + kPaper + " --autosave /dev/null --console none --port 0", 20);
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_NE(r.output.find("cannot write /dev/null: it is a character device"), std::string::npos)
        << r.output;
    struct stat st {};
    ASSERT_EQ(::stat("/dev/null", &st), 0);
    EXPECT_TRUE(S_ISCHR(st.st_mode));
}

TEST(CommandLineFiles, ResumeNamesAnInvalidAutosaveAndTheWayOut) {
    TempDir d("shoal-cli-files");
    const fs::path autosave = d.path() / "autosave.json";
    nlohmann::json mission = nlohmann::json::parse(std::ifstream(kPaper));
    mission["time"]["step"] = -1;  // valid JSON, an invalid mission
    std::ofstream(autosave) << mission.dump();
    const Ran r = shoal("serve " + kPaper + " --autosave " + autosave.string() +
                            " --resume --console none "
                            "--port 0",
                        20);
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("time.step"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("in the autosave " + autosave.string()), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("without --resume"), std::string::npos) << r.output;
}

TEST(CommandLineFiles, ServeRemovesTheTemporariesOfAKilledServe) {
    TempDir d("shoal-cli-files");
    const fs::path autosave = d.path() / "autosave.json";
    const fs::path leftover = d.path() / "autosave.json.tmp.99999999.3";
    std::ofstream(leftover) << "half a mission";
    // --console none: the server runs until timeout stops it.
    const Ran r = shoal("serve " + kPaper + " --autosave " + autosave.string() +
                            " --console none --port 0 --paused",
                        3);
    EXPECT_NE(r.output.find("removed 1 temporary file(s)"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(leftover));
}

}  // namespace
