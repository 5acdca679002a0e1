// Missions written back: every field, in the order of Mission's members; each compact part
// (a generated fleet, a sparse topology) in the form it was written.
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>

#include "sim/io/durable_file.hpp"
#include "sim/mission/json_fields.hpp"
#include "sim/mission/mission_field_visitors.hpp"
#include "sim/mission/mission_json.hpp"
#include "sim/mission/mission_sections.hpp"
#include "sim/mission/timeline_json.hpp"

namespace shoal {

namespace {

using nlohmann::json;

// Built for both json (sorted keys, the declared return type) and ordered_json (the file
// keeps the declarations' order, which reads better).
template <class Json>
Json mission_json(const Mission& m) {
    Json j;
    j["name"] = m.name;
    j["description"] = m.description;
    j["seed"] = m.seed;
    visit_plain_sections(m, [&](const char* key, const auto& section) {
        if constexpr (std::is_same_v<std::decay_t<decltype(section)>, LeaderSpec>) {
            j[key] = leader_json<Json>(section);
        } else {
            write_section(j[key], section);
        }
    });

    Json& vehicles = j["vehicles"];
    write_section(vehicles, m.vehicles);
    vehicles["parameters"] = nullptr;
    if (m.vehicles.parameters) write_section(vehicles["parameters"], *m.vehicles.parameters);
    if (m.vehicles.fleet) {
        vehicles["fleet"] = fleet_json<Json>(m.vehicles, m.leader);
    } else {
        vehicles["followers"] = Json::array();
        for (const auto& f : m.vehicles.followers) {
            Json follower;
            write_section(follower, f);
            vehicles["followers"].push_back(std::move(follower));
        }
    }

    j["topology"] = topology_json<Json>(m);

    Json& channel = j["channel"];
    write_section(channel, m.channel);
    write_section(channel["delay"], m.channel.delay);
    write_section(channel["acoustic"], m.channel.acoustic);
    channel["links"] = Json::array();
    for (const auto& link : m.channel.links) {
        Json l;
        write_section(l, link);
        channel["links"].push_back(std::move(l));
    }

    Json& disturbance = j["disturbance"];
    write_section(disturbance, m.disturbance);
    for (std::size_t k = 0; k < kDofNames.size(); ++k) {
        Json segments = Json::array();
        for (const auto& s : m.disturbance.dofs[k]) {
            Json segment;
            write_section(segment, s);
            segments.push_back(std::move(segment));
        }
        disturbance["dofs"][std::string(kDofNames[k])] = std::move(segments);
    }
    j["environment"] = environment_json<Json>(m.environment);
    // An empty timeline is left out, so that a mission without one is written as before.
    if (!m.timeline.empty()) {
        Json& timeline = j["timeline"];
        timeline = Json::array();
        for (const auto& a : m.timeline) timeline.push_back(action_json<Json>(a));
    }
    return j;
}

}  // namespace

nlohmann::json mission_to_json(const Mission& m) {
    return mission_json<json>(m);
}

std::string mission_file_text(const Mission& m) {
    return mission_json<nlohmann::ordered_json>(m).dump(2) + "\n";
}

void save_mission_file(const Mission& m, const std::string& path) {
    try {
        write_file_durably(path, mission_file_text(m));
    } catch (const std::runtime_error& e) {
        refuse(path, e.what());
    }
}

}  // namespace shoal
