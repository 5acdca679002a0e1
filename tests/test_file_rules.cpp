// What shoal may read and write (sim/io/file_rules.hpp, sim/io/missions_folder.hpp): regular
// files only, within a size, and a served console's Open and Save only by name, in one folder.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "sim/io/durable_file.hpp"
#include "sim/io/file_rules.hpp"
#include "sim/io/missions_folder.hpp"
#include "sim/live/runner.hpp"
#include "sim/mission/mission_json.hpp"
#include "tests/support/temp_dir.hpp"
#include "ui/commands.hpp"

namespace shoal {
namespace {

namespace fs = std::filesystem;

void write_text(const std::string& path, const std::string& text) {
    std::ofstream(path, std::ios::binary) << text;
}

template <class F>
std::string refusal_of(F&& f) {
    try {
        f();
    } catch (const std::exception& e) {
        return e.what();
    }
    return "";
}

TEST(FileRules, ReadsOnlyRegularFilesWithinTheirLimit) {
    TempDir d("shoal-files");
    fs::create_directories(d.path() / "missions");
    write_text(d / "a.txt", "hello");
    EXPECT_EQ(read_regular_file(d / "a.txt", 5, "note"), "hello");
    EXPECT_NE(refusal_of([&] {
                  read_regular_file(d / "a.txt", 4, "note");
              }).find("is 5 bytes, more than the 4 a note may have"),
              std::string::npos);
    // /dev/zero reads without end: refused before a byte is read.
    EXPECT_NE(refusal_of([] {
                  read_regular_file("/dev/zero", 1 << 20, "mission");
              }).find("mission /dev/zero: cannot open: it is a character device"),
              std::string::npos);
    EXPECT_NE(refusal_of([&] {
                  read_regular_file(d.path().string(), 1 << 20, "mission");
              }).find("it is a folder"),
              std::string::npos);
    // A FIFO with no writer would block an ordinary open for good.
    ASSERT_EQ(::mkfifo((d / "fifo").c_str(), 0600), 0);
    EXPECT_NE(refusal_of([&] { read_regular_file(d / "fifo", 1 << 20, "mission"); }).find("a FIFO"),
              std::string::npos);
    EXPECT_NE(refusal_of([&] { read_regular_file(d / "none", 1, "mission"); }).find("cannot open"),
              std::string::npos);
}

TEST(FileRules, MissionFilesAreRefusedWhenNotRegularOrTooLarge) {
    TempDir d("shoal-files");
    fs::create_directories(d.path() / "missions");
    const std::string big = d / "big.json";
    write_text(big, std::string(kMaxMissionFileBytes + 1, ' '));
    const std::string why = refusal_of([&] { load_mission_file(big); });
    EXPECT_NE(why.find(big), std::string::npos) << why;
    EXPECT_NE(why.find("more than the 1048576 a mission may have"), std::string::npos) << why;
    EXPECT_NE(refusal_of([] { load_mission_file("/dev/zero"); }).find("character device"),
              std::string::npos);
}

TEST(FileRules, WritesNeverReplaceWhatIsNotARegularFile) {
    TempDir d("shoal-files");
    fs::create_directories(d.path() / "missions");
    EXPECT_NE(refusal_of([] {
                  write_file_durably("/dev/null", "x");
              }).find("cannot write /dev/null: it is a character device"),
              std::string::npos);
    struct stat st {};
    ASSERT_EQ(::stat("/dev/null", &st), 0);
    EXPECT_TRUE(S_ISCHR(st.st_mode)) << "the device node is still a device";

    write_text(d / "target", "kept");
    fs::create_symlink(d / "target", d / "link");
    EXPECT_NE(refusal_of([&] { write_file_durably(d / "link", "new"); }).find("a symbolic link"),
              std::string::npos);
    EXPECT_TRUE(fs::is_symlink(d / "link"));
    EXPECT_NE(refusal_of([&] { write_file_durably(d / "missions", "new"); }).find("a folder"),
              std::string::npos);
    EXPECT_NE(refusal_of([&] {
                  save_mission_file(load_mission_file(SHOAL_SOURCE_DIR "/missions/paper.json"),
                                    "/dev/null");
              }).find("character device"),
              std::string::npos);

    write_file_durably(d / "fresh", "one");
    write_file_durably(d / "fresh", "two");
    std::ifstream in(d / "fresh");
    EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), "two");
    int files = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(d.path())) ++files;
    EXPECT_EQ(files, 4) << "missions, target, link and fresh: no temporary is left";
}

TEST(FileRules, LeftoverTemporariesOfDeadWritersAreRemoved) {
    TempDir d("shoal-files");
    fs::create_directories(d.path() / "missions");
    const std::string target = d / "autosave.json";
    // A PID that cannot be running (above the kernel's pid_max of 2^22).
    write_text(target + ".tmp.99999999.0", "half");
    write_text(target + ".tmp." + std::to_string(::getpid()) + ".7", "a write in progress");
    write_text(target + ".tmp.notapid", "not ours");
    write_text(d / "other.json.tmp.99999999.0", "another file's");
    EXPECT_EQ(remove_leftover_temporaries(target), 1);
    EXPECT_FALSE(fs::exists(target + ".tmp.99999999.0"));
    EXPECT_TRUE(fs::exists(target + ".tmp." + std::to_string(::getpid()) + ".7"));
    EXPECT_TRUE(fs::exists(target + ".tmp.notapid"));
    EXPECT_TRUE(fs::exists(d / "other.json.tmp.99999999.0"));
}

TEST(MissionsFolder, TakesNamesNotPaths) {
    for (const char* bad : {"", "/etc/passwd.json", "../x.json", "a/b.json", "a\\b.json", ".x.json",
                            "x..json", "x.txt", "x", "tab\t.json"}) {
        EXPECT_FALSE(MissionsFolder::name_problem(bad).empty()) << '"' << bad << '"';
    }
    EXPECT_EQ(MissionsFolder::name_problem("paper.json"), "");
    EXPECT_EQ(MissionsFolder::name_problem("my mission-2.json"), "");
    EXPECT_FALSE(
        MissionsFolder::name_problem(std::string(kMaxMissionNameBytes, 'a') + ".json").empty());
    EXPECT_NE(MissionsFolder::name_problem("../x.json").find("'/'"), std::string::npos);
}

TEST(MissionsFolder, ReadsAndWritesOnlyInsideAndNeverThroughALink) {
    TempDir d("shoal-files");
    fs::create_directories(d.path() / "missions");
    const MissionsFolder folder(d / "missions");
    const std::string paper = SHOAL_SOURCE_DIR "/missions/paper.json";
    const std::string text = mission_file_text(load_mission_file(paper));
    folder.write("saved.json", text);
    EXPECT_EQ(folder.read("saved.json"), text);
    EXPECT_EQ(folder.name_of(d / "missions/saved.json"), "saved.json");
    EXPECT_EQ(folder.name_of(paper), "") << "a file elsewhere has no name in the folder";

    write_text(d / "outside.json", text);
    fs::create_symlink(d / "outside.json", d / "missions/link.json");
    fs::create_symlink("/dev/zero", d / "missions/zero.json");
    EXPECT_NE(refusal_of([&] { folder.read("link.json"); }).find("symbolic link"),
              std::string::npos);
    EXPECT_NE(refusal_of([&] { folder.read("zero.json"); }).find("symbolic link"),
              std::string::npos);
    EXPECT_NE(refusal_of([&] { folder.write("link.json", "{}"); }).find("symbolic link"),
              std::string::npos);
    std::ifstream outside(d / "outside.json");
    EXPECT_EQ(std::string(std::istreambuf_iterator<char>(outside), {}), text)
        << "the file behind the link is untouched";
    EXPECT_NE(refusal_of([&] { folder.write("../escaped.json", "{}"); }).find("'/'"),
              std::string::npos);
    EXPECT_FALSE(fs::exists(d / "escaped.json"));
    EXPECT_NE(refusal_of([] { MissionsFolder("/no/such/folder"); }).find("not an existing folder"),
              std::string::npos);
}

TEST(MissionsFolder, AServedConsoleSinkOpensAndSavesOnlyByName) {
    TempDir d("shoal-files");
    fs::create_directories(d.path() / "missions");
    const std::string paper = SHOAL_SOURCE_DIR "/missions/paper.json";
    RunnerOptions o;
    o.start_paused = true;
    Runner runner(load_mission_file(paper), o);
    RunnerCommands commands(runner, MissionsFolder(d / "missions"));

    EXPECT_NE(refusal_of([&] { commands.load_mission(paper); }).find("'/'"), std::string::npos)
        << "an absolute path is refused";
    EXPECT_NE(refusal_of([&] { commands.load_mission("/dev/zero"); }).find("'/'"),
              std::string::npos);
    commands.save_mission(runner.mission(), "/tmp/shoal-escaped.json");
    commands.save_mission(runner.mission(), "kept.json");
    const std::vector<Outcome> outcomes = commands.take_outcomes();
    ASSERT_EQ(outcomes.size(), 2u);
    EXPECT_FALSE(outcomes[0].result.ok());
    EXPECT_NE(outcomes[0].result.message.find("'/'"), std::string::npos);
    EXPECT_FALSE(fs::exists("/tmp/shoal-escaped.json"));
    EXPECT_TRUE(outcomes[1].result.ok()) << outcomes[1].result.message;
    EXPECT_EQ(mission_to_json(commands.load_mission("kept.json")),
              mission_to_json(runner.mission()));
}

}  // namespace
}  // namespace shoal
