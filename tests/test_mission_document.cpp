// Missions built on missions: `extends` chains applied as JSON merge patches (RFC 7386), cycles
// refused naming the files, and `--set PATH=VALUE` overrides (sim/mission/mission_document.hpp).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "sim/mission/mission_document.hpp"
#include "sim/mission/mission_json.hpp"
#include "tests/support/refusal.hpp"
#include "tests/support/temp_dir.hpp"

namespace shoal {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

void write_json(const fs::path& file, const json& j) {
    fs::create_directories(file.parent_path());
    std::ofstream(file) << j.dump(2);
}

const fs::path kPaperFile = fs::path(SHOAL_SOURCE_DIR) / "missions" / "paper.json";

TEST(MissionExtends, AChildIsItsParentPatched) {
    TempDir dir;
    write_json(dir.path() / "child.json",
               {{"extends", fs::relative(kPaperFile, dir.path()).string()},
                {"name", "child"},
                {"channel", {{"delay", {{"model", "constant"}, {"value", 1.0}}}}}});
    const Mission parent = load_mission_file(kPaperFile.string());
    const Mission child = load_mission_file((dir.path() / "child.json").string());
    Mission expected = parent;
    expected.name = "child";
    expected.channel.delay.model = DelaySpec::Model::constant;
    expected.channel.delay.value = 1.0;
    EXPECT_EQ(child, expected);
    // Written whole: no extends, and it reads back as the same mission.
    const json written = mission_to_json(child);
    EXPECT_FALSE(written.contains("extends"));
    EXPECT_EQ(mission_from_json(written), child);
}

TEST(MissionExtends, ChainsApplyFromTheFarthestAncestor) {
    TempDir dir;
    write_json(dir.path() / "a.json", {{"extends", fs::absolute(kPaperFile).string()},
                                       {"name", "a"},
                                       {"trigger", {{"kappa4", 0.3}, {"kappa5", 0.4}}}});
    write_json(dir.path() / "sub" / "b.json",
               {{"extends", "../a.json"}, {"name", "b"}, {"trigger", {{"kappa5", 0.5}}}});
    const Mission b = load_mission_file((dir.path() / "sub" / "b.json").string());
    EXPECT_EQ(b.name, "b");
    EXPECT_EQ(b.trigger.kappa4, 0.3);            // from a
    EXPECT_EQ(b.trigger.kappa5, 0.5);            // b over a
    EXPECT_EQ(b.vehicles.followers.size(), 5u);  // from paper.json
}

TEST(MissionExtends, ACycleIsRefusedNamingTheFiles) {
    TempDir dir;
    write_json(dir.path() / "x.json", {{"extends", "y.json"}});
    write_json(dir.path() / "y.json", {{"extends", "./sub/../x.json"}});
    fs::create_directories(dir.path() / "sub");
    const std::string x = fs::canonical(dir.path() / "x.json").string();
    const std::string y = fs::canonical(dir.path() / "y.json").string();
    expect_refused([&] { load_mission_file(x); }, "extends",
                   "a cycle: " + x + " -> " + y + " -> " + x);
    write_json(dir.path() / "self.json", {{"extends", "self.json"}});
    expect_refused([&] { load_mission_file((dir.path() / "self.json").string()); }, "extends",
                   "a cycle");
}

TEST(MissionExtends, ABadLinkIsRefusedWithItsReason) {
    TempDir dir;
    write_json(dir.path() / "missing.json", {{"extends", "nowhere.json"}});
    expect_refused([&] { load_mission_file((dir.path() / "missing.json").string()); }, "extends",
                   "nowhere.json");
    write_json(dir.path() / "number.json", {{"extends", 3}});
    expect_refused([&] { load_mission_file((dir.path() / "number.json").string()); }, "extends",
                   "must name the mission file");
    std::ofstream(dir.path() / "broken.json") << "{not json";
    write_json(dir.path() / "child.json", {{"extends", "broken.json"}});
    expect_refused([&] { load_mission_file((dir.path() / "child.json").string()); }, "extends",
                   "not valid JSON");
    // A chain longer than kMaxExtendsDepth.
    for (std::size_t k = 0; k <= kMaxExtendsDepth + 1; ++k) {
        write_json(dir.path() / ("c" + std::to_string(k) + ".json"),
                   {{"extends", "c" + std::to_string(k + 1) + ".json"}});
    }
    expect_refused([&] { load_mission_file((dir.path() / "c0.json").string()); }, "extends",
                   "a chain of more than");
}

TEST(MissionExtends, AMissionSentWholeMayNotExtend) {
    json j = mission_to_json(load_mission_file(kPaperFile.string()));
    j["extends"] = "/etc/passwd";
    expect_json_refused(j, "extends", "send the whole mission");
}

TEST(MissionSet, OverridesApplyInOrderAndAreValidated) {
    const Mission m = load_mission_file(
        kPaperFile.string(),
        {parse_mission_override("channel.delay.model=constant"),
         parse_mission_override("channel.delay.value=1.5"),
         parse_mission_override("vehicles.followers[1].eta[2]=4"),
         parse_mission_override("trigger.kappa5=0.1"), parse_mission_override("trigger.kappa5=0.3"),
         parse_mission_override("controller.power_cap=null")});
    EXPECT_EQ(m.channel.delay.model, DelaySpec::Model::constant);
    EXPECT_EQ(m.channel.delay.value, 1.5);
    EXPECT_EQ(m.vehicles.followers[1].eta[2], 4.0);
    EXPECT_EQ(m.trigger.kappa5, 0.3);
    EXPECT_FALSE(m.controller.power_cap.has_value());
    expect_refused(
        [&] { load_mission_file(kPaperFile.string(), {parse_mission_override("fxtdo.k3=-1")}); },
        "fxtdo.k3", "");
}

TEST(MissionSet, MalformedOverridesAreRefused) {
    expect_refused([] { parse_mission_override("fxtdo.k3"); }, "--set", "PATH=VALUE");
    expect_refused([] { parse_mission_override("=3"); }, "--set", "PATH=VALUE");
    expect_refused([] { parse_mission_override("a[x]=3"); }, "--set", "whole number");
    expect_refused(
        [] {
            load_mission_file(kPaperFile.string(),
                              {parse_mission_override("vehicles.followers[9].eta=[]")});
        },
        "--set vehicles.followers[9].eta", "past the end");
    expect_refused(
        [] { load_mission_file(kPaperFile.string(), {parse_mission_override("fxtdo.k3.x=1")}); },
        "--set fxtdo.k3.x", "not an object or an array");
}

}  // namespace
}  // namespace shoal
