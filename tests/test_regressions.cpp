// Every finding of the fuzzers (scripts/fuzz.sh, docs/reliability.md) is kept as its input in
// tests/regressions/<target>/<name> and replayed here through the same function the fuzzer ran
// (fuzz/targets.hpp): each must now be handled, i.e. accepted or refused with its reason.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <string_view>

#include "fuzz/targets.hpp"

namespace shoal {
namespace {

namespace fs = std::filesystem;

using Target = std::function<std::string(std::string_view)>;

const std::map<std::string, Target>& targets() {
    static const std::map<std::string, Target> all = {
        {"mission", fuzz::mission_input},
        {"patch", fuzz::patch_input},
        {"api", fuzz::api_input},
        {"console", fuzz::console_input},
        {"expression", fuzz::expression_input},
        {"recording", fuzz::recording_input},
    };
    return all;
}

std::string read_bytes(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    std::ostringstream out;
    out << in.rdbuf();
    return out.str();
}

TEST(FuzzRegressions, EveryKeptFindingIsHandled) {
    const fs::path root = fs::path(SHOAL_SOURCE_DIR) / "tests" / "regressions";
    if (!fs::exists(root)) GTEST_SKIP() << "no findings kept yet";
    int replayed = 0;
    for (const auto& folder : fs::directory_iterator(root)) {
        if (!folder.is_directory()) continue;
        const auto target = targets().find(folder.path().filename().string());
        ASSERT_NE(target, targets().end()) << folder.path() << " names no fuzz target";
        for (const auto& file : fs::directory_iterator(folder.path())) {
            if (file.path().filename() == "README.md") continue;
            EXPECT_EQ(target->second(read_bytes(file.path())), "") << file.path();
            ++replayed;
        }
    }
    EXPECT_GT(replayed, 0);
}

// The replay can fail: a target tells a handled input from a finding (here, the paper mission
// is accepted and runs; text that is not JSON is refused before any of our code sees it).
TEST(FuzzRegressions, TargetsAcceptValidInput) {
    EXPECT_EQ(
        fuzz::mission_input(read_bytes(fs::path(SHOAL_SOURCE_DIR) / "missions" / "paper.json")),
        "");
    EXPECT_EQ(fuzz::mission_input("not json"), "");
    EXPECT_EQ(fuzz::patch_input(R"({"controller": {"kappa2": 3}})"), "");
    EXPECT_EQ(fuzz::api_input("GET /api/v1/state\n"), "");
    EXPECT_EQ(fuzz::expression_input("2 + sin(0.1*pi*t)"), "");
    EXPECT_EQ(fuzz::recording_input("not an MCAP file"), "");
}

}  // namespace
}  // namespace shoal
