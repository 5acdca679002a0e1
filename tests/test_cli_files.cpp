// The command line's files, through the real binary: what it writes refuses a target that is not
// a regular file (a FIFO would block a plain open for good, a device would be replaced by a
// rename), and `serve` names a bad autosave and cleans up after a killed predecessor.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/support/run_shoal.hpp"
#include "tests/support/temp_dir.hpp"

namespace {

namespace fs = std::filesystem;

using shoal::Result;
using shoal::run_shoal;
using shoal::TempDir;

const std::string kPaperPath = SHOAL_SOURCE_DIR "/missions/paper.json";

TEST(CommandLineFiles, RunOutRefusesAFifoInsteadOfWaitingOnIt) {
    TempDir d("shoal-cli-files");
    ASSERT_EQ(::mkfifo((d.path() / "timeseries.csv").c_str(), 0600), 0);
    const Result r =
        run_shoal(d, "run " + kPaperPath + " --t-end 1 --out " + d.path().string(), 30);
    EXPECT_EQ(r.exit_code, 1) << r.err << " (124: it waited on the FIFO)";
    EXPECT_NE(r.err.find("timeseries.csv: it is a FIFO; shoal writes only regular files"),
              std::string::npos)
        << r.err;
}

TEST(CommandLineFiles, ServeRefusesAnAutosaveThatIsADevice) {
    TempDir d("shoal-cli-files");
    const Result r =
        run_shoal(d, "serve " + kPaperPath + " --autosave /dev/null --console none --port 0", 20);
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_NE(r.err.find("cannot write /dev/null: it is a character device"), std::string::npos)
        << r.err;
    struct stat st {};
    ASSERT_EQ(::stat("/dev/null", &st), 0);
    EXPECT_TRUE(S_ISCHR(st.st_mode));
}

TEST(CommandLineFiles, ResumeNamesAnInvalidAutosaveAndTheWayOut) {
    TempDir d("shoal-cli-files");
    const fs::path autosave = d.path() / "autosave.json";
    nlohmann::json mission = nlohmann::json::parse(std::ifstream(kPaperPath));
    mission["time"]["step"] = -1;  // valid JSON, an invalid mission
    std::ofstream(autosave) << mission.dump();
    const Result r = run_shoal(d,
                               "serve " + kPaperPath + " --autosave " + autosave.string() +
                                   " --resume --console none --port 0",
                               20);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("time.step"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("in the autosave " + autosave.string()), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("without --resume"), std::string::npos) << r.err;
}

TEST(CommandLineFiles, ServeRemovesTheTemporariesOfAKilledServe) {
    TempDir d("shoal-cli-files");
    const fs::path autosave = d.path() / "autosave.json";
    const fs::path leftover = d.path() / "autosave.json.tmp.99999999.3";
    std::ofstream(leftover) << "half a mission";
    // --console none: the server runs until timeout stops it.
    const Result r = run_shoal(d,
                               "serve " + kPaperPath + " --autosave " + autosave.string() +
                                   " --console none --port 0 --paused",
                               3);
    EXPECT_NE(r.err.find("removed 1 temporary file(s)"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(leftover));
}

}  // namespace
