// A per-link override (channel.links[]) and a disturbance segment (disturbance.dofs.*[]) are
// declared once (visit_fields, sim/mission/mission_fields.hpp), and the declaration drives their
// reading, writing, the field table of docs/missions.md and the JSON schema. A member left out of
// the declaration would be neither written nor read back: its test below fails.
#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "sim/mission/mission_docs.hpp"
#include "sim/mission/mission_field_visitors.hpp"

namespace shoal {
namespace {

using nlohmann::json;

// Every member, by a structured binding: a member added to the struct does not compile here until
// it is listed, and the tests then ask for one perturbation per member. Only their types are used.
[[maybe_unused]] auto members(LinkSpec& l) {
    auto& [to, from, delay, loss] = l;
    return std::tie(to, from, delay, loss);
}
[[maybe_unused]] auto members(DisturbanceSegment& s) {
    auto& [until, expression] = s;
    return std::tie(until, expression);
}

template <class S>
using Perturbation = std::function<void(S&)>;

std::set<std::string> key_set(const json& object) {
    std::set<std::string> keys;
    for (auto it = object.begin(); it != object.end(); ++it) keys.insert(it.key());
    return keys;
}

// Each perturbation sets one member of a default S away from its default. Each must move exactly
// one written key, each a different one, and read back; the keys moved are the declared ones,
// which are the keys written (in the declaration's order), the rows of the table under
// `table_path` and the properties of `schema`.
template <class S>
void expect_every_member_declared(const std::vector<Perturbation<S>>& perturbations,
                                  const std::string& table_path, const json& schema) {
    S probe;
    ASSERT_EQ(perturbations.size(), std::tuple_size_v<decltype(members(probe))>)
        << "one perturbation per member";
    std::vector<std::string> declared;
    for (const auto key : section_keys(S{})) declared.emplace_back(key);

    json base;
    write_section(base, S{});
    std::set<std::string> moved;
    for (std::size_t p = 0; p < perturbations.size(); ++p) {
        S s;
        perturbations[p](s);
        ASSERT_FALSE(s == S{}) << "perturbation " << p << " changes nothing";
        json j;
        write_section(j, s);
        std::vector<std::string> changed;
        for (auto it = j.begin(); it != j.end(); ++it) {
            if (base[it.key()] != *it) changed.push_back(it.key());
        }
        ASSERT_EQ(changed.size(), 1u) << "member " << p << " is not written, or not alone";
        EXPECT_TRUE(moved.insert(changed[0]).second) << changed[0] << " moved twice";
        S back;
        read_plain(j, table_path, back);
        EXPECT_TRUE(back == s) << changed[0] << " does not read back";
    }
    EXPECT_EQ(moved, std::set<std::string>(declared.begin(), declared.end()));

    nlohmann::ordered_json in_order;
    write_section(in_order, S{});
    std::vector<std::string> written;
    for (auto it = in_order.begin(); it != in_order.end(); ++it) written.push_back(it.key());
    EXPECT_EQ(written, declared) << "the writer's keys, in the declaration's order";

    const std::string table = mission_field_table();
    for (const auto& key : declared) {
        EXPECT_NE(table.find("\n| `" + table_path + "." + key + "` |"), std::string::npos)
            << key << " has no row in the field table";
    }
    EXPECT_EQ(key_set(schema.at("properties")), std::set<std::string>(moved))
        << "the schema's properties";
    EXPECT_FALSE(schema.at("additionalProperties").get<bool>());
}

TEST(MissionDeclarations, EveryLinkOverrideMemberIsDeclared) {
    const json links = mission_schema()["properties"]["channel"]["properties"]["links"].at("items");
    expect_every_member_declared<LinkSpec>({
                                               [](LinkSpec& l) { l.to = 3; },
                                               [](LinkSpec& l) { l.from = 2; },
                                               [](LinkSpec& l) {
                                                   l.delay = DelaySpec{};
                                                   l.delay->value = 0.7;
                                               },
                                               [](LinkSpec& l) { l.loss = 0.25; },
                                           },
                                           "channel.links[]", links);
    EXPECT_TRUE(links["properties"]["delay"]["nullable"].get<bool>());
    EXPECT_EQ(links["properties"]["delay"]["properties"]["model"]["enum"],
              json({"constant", "expression", "acoustic"}));
}

TEST(MissionDeclarations, EveryDisturbanceSegmentMemberIsDeclared) {
    const json dofs = mission_schema()["properties"]["disturbance"]["properties"]["dofs"];
    for (const auto dof : kDofNames) {
        EXPECT_EQ(dofs["properties"][std::string(dof)]["items"], dofs["properties"]["u"]["items"])
            << dof;
    }
    expect_every_member_declared<DisturbanceSegment>(
        {
            [](DisturbanceSegment& s) { s.until = 12.5; },
            [](DisturbanceSegment& s) { s.expression = "0.1*t"; },
        },
        "disturbance.dofs.{u,v,w,q,r}[]", dofs["properties"]["u"].at("items"));
}

// null is "forever" both ways: JSON has no infinity.
TEST(MissionDeclarations, ASegmentsEndIsNullForever) {
    DisturbanceSegment s;
    json j;
    write_section(j, s);
    EXPECT_TRUE(j["until"].is_null());
    s.until = 3.0;
    read_plain(json{{"until", nullptr}}, "disturbance.dofs.u[0]", s);
    EXPECT_EQ(s.until, std::numeric_limits<double>::infinity());
    read_plain(json{{"until", 4.5}}, "disturbance.dofs.u[0]", s);
    EXPECT_EQ(s.until, 4.5);
}

}  // namespace
}  // namespace shoal
