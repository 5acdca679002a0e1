// Foxglove's side of `shoal serve --foxglove` without a socket: the live parameters are the
// controller's gains and powers and the trigger's thresholds, set by name and refused with it;
// the protocol's frames are laid out as foxglove.websocket.v1 has them; the advertised channels
// are the recording's. The bridge over a real socket is tests/foxglove/ (Foxglove's own client).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "foxglove/parameters.hpp"
#include "foxglove/protocol.hpp"
#include "record/channels.hpp"
#include "sim/mission/mission_json.hpp"
#include "tests/support/missions.hpp"

namespace shoal {
namespace {

using nlohmann::json;

TEST(FoxgloveParameters, AreTheGainsAndTheTriggerThresholds) {
    const Mission m = paper_mission();
    const auto all = live_parameters(m);
    const auto value = [&](const std::string& name) {
        for (const LiveParameter& p : all)
            if (p.name == name) return p.value;
        ADD_FAILURE() << name << " is not a live parameter";
        return std::nan("");
    };
    EXPECT_EQ(value("controller.kappa1"), m.controller.kappa1);
    EXPECT_EQ(value("controller.rho2"), m.controller.rho2);
    EXPECT_EQ(value("controller.linear_zone"), m.controller.linear_zone);
    EXPECT_EQ(value("trigger.kappa4"), m.trigger.kappa4);
    EXPECT_EQ(value("trigger.kappa5"), m.trigger.kappa5);
    EXPECT_EQ(value("trigger.static_threshold"), m.trigger.static_threshold);
    for (const LiveParameter& p : all) {
        EXPECT_NE(p.name, "controller.power_cap") << "optional: null is not a number";
        EXPECT_NE(p.name, "controller.law") << "a choice is not a number";
    }
    EXPECT_EQ(all.size(), 17u + 3u) << "16 gains and powers, linear_zone; three thresholds";
    const auto some = live_parameters(m, {"trigger.kappa4", "nothing.here"});
    ASSERT_EQ(some.size(), 1u) << "unknown names are left out";
    EXPECT_EQ(some[0].name, "trigger.kappa4");
}

TEST(FoxgloveParameters, SetOnlyWhatIsNamedOrRefuseWithTheName) {
    const Mission m = paper_mission();
    const Mission edited =
        with_parameters(m, {{"controller.kappa1", 0.25}, {"trigger.kappa5", 0.3}});
    Mission expected = m;
    expected.controller.kappa1 = 0.25;
    expected.trigger.kappa5 = 0.3;
    EXPECT_EQ(mission_to_json(edited), mission_to_json(expected));
    try {
        with_parameters(m, {{"time.step", 0.02}});
        ADD_FAILURE() << "time.step is not a live parameter";
    } catch (const ParameterError& e) {
        EXPECT_EQ(e.name, "time.step");
        EXPECT_NE(std::string(e.what()).find("not a live parameter"), std::string::npos);
    }
    EXPECT_THROW(
        with_parameters(m, {{"controller.kappa1", std::numeric_limits<double>::infinity()}}),
        ParameterError);
    // Out of range is validate_mission's to refuse, with the JSON path, as for any live edit.
    const Mission negative = with_parameters(m, {{"controller.kappa1", -1.0}});
    try {
        validate_mission(negative);
        ADD_FAILURE() << "a negative gain was accepted";
    } catch (const MissionError& e) {
        EXPECT_NE(std::string(e.what()).find("controller.kappa1"), std::string::npos) << e.what();
    }
}

TEST(FoxgloveProtocol, BinaryFramesAreLittleEndian) {
    const std::string m = foxglove::message_data(0x01020304u, 0x1122334455667788ull, "{}");
    ASSERT_EQ(m.size(), 1u + 4u + 8u + 2u);
    EXPECT_EQ(m[0], 1) << "opcode 1: message data";
    EXPECT_EQ(static_cast<unsigned char>(m[1]), 0x04);
    EXPECT_EQ(static_cast<unsigned char>(m[4]), 0x01);
    EXPECT_EQ(static_cast<unsigned char>(m[5]), 0x88);
    EXPECT_EQ(static_cast<unsigned char>(m[12]), 0x11);
    EXPECT_EQ(m.substr(13), "{}");
    const std::string t = foxglove::time_frame(1000000000ull);
    ASSERT_EQ(t.size(), 9u);
    EXPECT_EQ(t[0], 2) << "opcode 2: time";
    EXPECT_EQ(static_cast<unsigned char>(t[1]), 0x00);
    EXPECT_EQ(static_cast<unsigned char>(t[2]), 0xca);  // 1e9 = 0x3b9aca00
}

TEST(FoxgloveProtocol, AdvertisesTheRecordingsChannels) {
    const json a = json::parse(foxglove::advertise(foxglove::recording_channels()));
    EXPECT_EQ(a["op"], "advertise");
    const auto specs = recording::channel_specs(false);
    ASSERT_EQ(a["channels"].size(), specs.size());
    for (std::size_t k = 0; k < specs.size(); ++k) {
        const json& c = a["channels"][k];
        EXPECT_EQ(c["id"], k + 1);
        EXPECT_EQ(c["topic"], std::string(specs[k].topic));
        EXPECT_EQ(c["schemaName"], specs[k].schema_name);
        EXPECT_EQ(c["schema"], specs[k].schema);
        EXPECT_EQ(c["encoding"], "json");
        EXPECT_EQ(c["schemaEncoding"], "jsonschema");
    }
    const json info = json::parse(foxglove::server_info("s1"));
    EXPECT_EQ(info["capabilities"], json({"time", "parameters"}));
}

TEST(FoxgloveProtocol, ReadsRequestsAndRefusesMalformedOnes) {
    const auto sub = std::get<foxglove::Subscribe>(
        foxglove::parse_request(R"({"op":"subscribe","subscriptions":[{"id":7,"channelId":3}]})"));
    ASSERT_EQ(sub.subscriptions.size(), 1u);
    EXPECT_EQ(sub.subscriptions[0], std::make_pair(7u, 3u));
    const auto set = std::get<foxglove::SetParameters>(foxglove::parse_request(
        R"({"op":"setParameters","parameters":[{"name":"trigger.kappa4","value":0.2}],"id":"x"})"));
    EXPECT_EQ(set.parameters[0].name, "trigger.kappa4");
    EXPECT_EQ(set.parameters[0].value, 0.2);
    EXPECT_EQ(set.id, "x");
    EXPECT_TRUE(std::holds_alternative<foxglove::OtherRequest>(
        foxglove::parse_request(R"({"op":"advertise","channels":[]})")));
    for (const char* bad : {"[]", "{}", R"({"op":"subscribe"})",
                            R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":1}]})",
                            R"({"op":"setParameters","parameters":[{"name":"a","value":"high"}]})",
                            R"({"op":"getParameters","parameterNames":[1]})", "not json"}) {
        EXPECT_THROW(foxglove::parse_request(bad), foxglove::ProtocolError) << bad;
    }
}

// assets/foxglove/shoal-layout.json names only what the bridge sends: its topics are channels,
// its plotted paths fields of /shoal/sample.
TEST(FoxgloveLayout, NamesOnlyChannelsAndFieldsThatExist) {
    std::ifstream file(SHOAL_SOURCE_DIR "/assets/foxglove/shoal-layout.json");
    const json layout = json::parse(file);
    std::set<std::string> topics;
    for (const auto& spec : recording::channel_specs(false)) topics.insert(std::string(spec.topic));
    std::set<std::string> fields;
    for (const auto& f : recording::kSampleFields) fields.insert(f.name);
    int plotted = 0;
    for (const auto& [id, config] : layout["configById"].items()) {
        if (config.contains("topics")) {
            for (const auto& [topic, shown] : config["topics"].items())
                EXPECT_TRUE(topics.contains(topic)) << id << ": " << topic;
        }
        if (config.contains("topicToRender")) EXPECT_TRUE(topics.contains(config["topicToRender"]));
        for (const json& path : config.value("paths", json::array())) {
            const std::string value = path["value"];
            const std::string prefix = "/shoal/sample.followers[:].";
            ASSERT_EQ(value.rfind(prefix, 0), 0u) << value;
            const std::string field =
                value.substr(prefix.size(), value.find('[', prefix.size()) - prefix.size());
            EXPECT_TRUE(fields.contains(field)) << value;
            ++plotted;
        }
    }
    EXPECT_GT(plotted, 0);
    EXPECT_TRUE(layout["configById"].contains("Parameters!shoal-parameters"));
}

}  // namespace
}  // namespace shoal
