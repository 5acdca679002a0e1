// `shoal snapshot --compare` (docs/console.md, "Snapshot tests in your CI"), as a user's CI runs
// it: a golden image written once, then compared, however the mission's path is spelled, with
// its own exit code, the differing panels named and a diff image written when the run changes.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "app/exit_codes.hpp"
#include "tests/support/run_shoal.hpp"
#include "tests/support/temp_dir.hpp"
#include "ui/platform/image_compare.hpp"

namespace {

namespace fs = std::filesystem;
using shoal::quote;
using shoal::run_shoal;
using shoal::TempDir;

const std::string kMission = std::string(SHOAL_SOURCE_DIR) + "/missions/paper.json";

// The paper mission with another delay on every link, under the same file name.
std::string delayed_copy(const TempDir& d) {
    std::ifstream in(kMission);
    nlohmann::json m = nlohmann::json::parse(in);
    m["channel"]["delay"] = {{"model", "constant"}, {"value", 0.3}};
    fs::create_directories(d.path() / "changed");
    const std::string path = d / "changed/paper.json";
    std::ofstream(path) << m.dump(2);
    return path;
}

TEST(CommandLineSnapshot, CompareMatchesForAnySpellingAndFailsWhenTheDelayChanges) {
    TempDir d("shoal-snapshot");
    const std::string golden = d / "golden.png", diff = d / "diff.png";
    const std::string common = " --at 20 --size 800x450";
    const auto wrote =
        run_shoal(d, "snapshot " + quote(kMission) + common + " --out " + quote(golden));
    ASSERT_EQ(wrote.exit_code, shoal::kExitOk) << wrote.out << wrote.err;

    // The same file by a relative path with detours: the same pixels.
    const std::string relative =
        fs::relative(fs::path(SHOAL_SOURCE_DIR) / "missions", fs::current_path()).string() +
        "/../missions/./paper.json";
    ASSERT_NE(relative, kMission);
    const auto same = run_shoal(d, "snapshot " + quote(relative) + common + " --compare " +
                                       quote(golden) + " --diff " + quote(diff));
    EXPECT_EQ(same.exit_code, shoal::kExitOk) << same.out << same.err;
    EXPECT_NE(same.out.find("matches"), std::string::npos) << same.out;
    EXPECT_TRUE(fs::exists(diff)) << "--diff is written when asked for, even on a match";
    const auto exact = shoal::compare_tiles(shoal::read_png(golden), shoal::read_png(golden), 20);
    EXPECT_EQ(exact.worst, 0.0);

    // Another delay: the plots and the formation move; exit 5, the panels named, a diff written.
    const std::string changed = delayed_copy(d);
    fs::remove(diff);
    const auto differs = run_shoal(d, "snapshot " + quote(changed) + common + " --compare " +
                                          quote(golden) + " --diff " + quote(diff));
    EXPECT_EQ(differs.exit_code, shoal::kExitImageDiffers) << differs.out << differs.err;
    EXPECT_NE(differs.out.find("differs from"), std::string::npos) << differs.out;
    EXPECT_NE(differs.out.find("plots"), std::string::npos) << differs.out;
    EXPECT_NE(differs.out.find(fs::absolute(diff).string()), std::string::npos) << differs.out;
    ASSERT_TRUE(fs::exists(diff));
    const shoal::Image image = shoal::read_png(diff);
    EXPECT_EQ(image.width, 800);
    EXPECT_EQ(image.height, 450);

    // A looser tolerance than any tile's difference lets it pass.
    const auto loose = run_shoal(d, "snapshot " + quote(changed) + common + " --compare " +
                                        quote(golden) + " --tolerance 255");
    EXPECT_EQ(loose.exit_code, shoal::kExitOk) << loose.out << loose.err;
}

TEST(CommandLineSnapshot, CompareWorksWithPanelAndSizeAndRefusesAnotherSize) {
    TempDir d("shoal-snapshot");
    const std::string golden = d / "plots.png";
    const std::string common = " --at 20 --panel plots --size 640x360";
    ASSERT_EQ(
        run_shoal(d, "snapshot " + quote(kMission) + common + " --out " + quote(golden)).exit_code,
        shoal::kExitOk);
    const auto same =
        run_shoal(d, "snapshot " + quote(kMission) + common + " --compare " + quote(golden));
    EXPECT_EQ(same.exit_code, shoal::kExitOk) << same.out << same.err;
    // Without --diff, a difference is drawn into GOLDEN-diff.png in the working directory.
    const auto differs =
        run_shoal(d, "snapshot " + quote(delayed_copy(d)) + common + " --compare " + quote(golden));
    EXPECT_EQ(differs.exit_code, shoal::kExitImageDiffers) << differs.out << differs.err;
    EXPECT_NE(differs.out.find("panels: plots;"), std::string::npos) << differs.out;
    const fs::path written = fs::current_path() / "plots-diff.png";
    EXPECT_TRUE(fs::exists(written)) << written;
    fs::remove(written);
    const auto other_size =
        run_shoal(d, "snapshot " + quote(kMission) +
                         " --at 20 --panel plots --size 600x360 --compare " + quote(golden));
    EXPECT_EQ(other_size.exit_code, shoal::kExitImageDiffers) << other_size.out;
    EXPECT_NE(other_size.out.find("give --size 640x360"), std::string::npos) << other_size.out;
}

}  // namespace
