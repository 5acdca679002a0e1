// Mission files read strictly: every key known, every value of its type, every refusal naming
// its JSON path; then validate_mission (sim/mission/mission_validate.cpp).
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <string_view>
#include <vector>

#include "sim/io/file_rules.hpp"
#include "sim/mission/json_fields.hpp"
#include "sim/mission/mission_field_visitors.hpp"
#include "sim/mission/mission_json.hpp"
#include "sim/mission/mission_sections.hpp"
#include "sim/mission/scheme.hpp"
#include "sim/mission/timeline_json.hpp"

namespace shoal {

namespace {

using nlohmann::json;

void read_follower(const json& j, const std::string& path, FollowerSpec& spec) {
    read_plain(j, path, spec);
}

// The followers are either listed or generated (vehicles.fleet); a fleet's initial states
// default to the leader's planned start, so the leader is read first.
void read_vehicles(const json& j, const std::string& path, const LeaderSpec& leader,
                   VehiclesSpec& v) {
    const Fields f = section_object(j, path, v, {"parameters", "fleet", "followers"});
    read_section(f, v);
    if (const json* p = f.find("parameters")) {
        if (p->is_null()) {
            v.parameters.reset();
        } else {
            VehicleParameters params;
            read_plain(*p, f.path("parameters"), params);
            v.parameters = params;
        }
    }
    const json* fleet = f.find("fleet");
    if (fleet != nullptr && fleet->is_null()) fleet = nullptr;
    const json* list = f.find("followers");
    if (fleet != nullptr && list != nullptr) {
        refuse(f.path("followers"),
               "the followers are either listed (followers) or generated (fleet), not both; "
               "a generated fleet's differences go in fleet.overrides");
    }
    if (fleet != nullptr) {
        read_fleet(*fleet, f.path("fleet"), leader, v);
    } else if (list != nullptr) {
        v.fleet.reset();
        const std::string list_path = f.path("followers");
        read_array(*list, list_path);
        v.followers.clear();
        v.followers.reserve(list->size());
        for (std::size_t i = 0; i < list->size(); ++i) {
            FollowerSpec spec;
            read_follower((*list)[i], index_path(list_path, i), spec);
            v.followers.push_back(std::move(spec));
        }
    }
}
void read_channel(const json& j, const std::string& path, ChannelSpec& c) {
    const Fields f = section_object(j, path, c, {"delay", "links", "acoustic"});
    read_section(f, c);
    if (const json* d = f.find("delay")) read_plain(*d, f.path("delay"), c.delay);
    if (const json* a = f.find("acoustic")) read_plain(*a, f.path("acoustic"), c.acoustic);
    if (const json* list = f.find("links")) {
        const std::string list_path = f.path("links");
        read_array(*list, list_path);
        c.links.clear();
        for (std::size_t i = 0; i < list->size(); ++i) {
            LinkSpec link;
            read_plain((*list)[i], index_path(list_path, i), link);
            c.links.push_back(std::move(link));
        }
    }
}

void read_disturbance(const json& j, const std::string& path, DisturbanceSpec& d) {
    const Fields f = section_object(j, path, d, {"dofs"});
    read_section(f, d);
    if (const json* dofs = f.find("dofs")) {
        const Fields df(*dofs, f.path("dofs"), kDofNames);
        for (std::size_t k = 0; k < kDofNames.size(); ++k) {
            const json* list = df.find(kDofNames[k]);
            if (list == nullptr) continue;
            const std::string list_path = df.path(kDofNames[k]);
            read_array(*list, list_path);
            auto& segments = d.dofs[k];
            segments.clear();
            for (std::size_t s = 0; s < list->size(); ++s) {
                DisturbanceSegment segment;
                read_plain((*list)[s], index_path(list_path, s), segment);
                segments.push_back(std::move(segment));
            }
        }
    }
}

json parse_mission_text(std::string_view text, const std::string& source) {
    try {
        return json::parse(text);
    } catch (const json::exception& e) {
        // parse_error for syntax, out_of_range for numbers such as 1e400.
        refuse(source, std::string("not valid JSON: ") + e.what());
    }
}

}  // namespace

Mission mission_from_json(const nlohmann::json& j, const std::string& folder) {
    Mission m;
    std::vector<std::string_view> keys = {"name",    "description", "seed",
                                          "scheme",  "vehicles",    "topology",
                                          "channel", "disturbance", "environment"};
    visit_plain_sections(m, [&](const char* key, const auto&) { keys.push_back(key); });
    keys.push_back("timeline");
    if (j.is_object() && j.contains("extends")) {
        refuse("extends",
               "a mission's extends names a file, and is resolved only when the mission is "
               "loaded from one (shoal run|validate|serve FILE, the console's Open): send the "
               "whole mission here");
    }
    const Fields f(j, "", keys);
    // The switches a mission does not name take its scheme's values (docs/scenario.md
    // section 9): practical unless it asks for the article's literal reading.
    if (const json* scheme = f.find("scheme")) {
        if (!scheme->is_string() || !scheme_from_name(scheme->get<std::string>())) {
            refuse("scheme", "must be \"practical\" or \"literal\"");
        }
        if (scheme_from_name(scheme->get<std::string>()) == Scheme::literal) {
            apply_literal_scheme(m);
        }
    }
    f.string("name", m.name);
    f.string("description", m.description);
    if (const json* seed = f.find("seed")) m.seed = read_seed(*seed, "seed");
    visit_plain_sections(m, [&](const char* key, auto& section) {
        const json* v = f.find(key);
        if (v == nullptr) return;
        if constexpr (std::is_same_v<std::decay_t<decltype(section)>, LeaderSpec>) {
            read_leader(*v, key, section);
        } else {
            read_plain(*v, key, section);
        }
    });
    // The leader is read (and its path checked) above: a generated fleet starts on its planned
    // start.
    validate_leader_path(m.leader, m.time.end);
    if (const json* v = f.find("vehicles")) read_vehicles(*v, "vehicles", m.leader, m.vehicles);
    // The topology's shape depends on the fleet's size, so that is checked first.
    check_fleet_size(m.vehicles.followers.size());
    if (const json* v = f.find("topology")) {
        read_topology(*v, "topology", m.vehicles.followers, m.topology);
    }
    if (const json* v = f.find("channel")) read_channel(*v, "channel", m.channel);
    if (const json* v = f.find("disturbance")) read_disturbance(*v, "disturbance", m.disturbance);
    if (const json* v = f.find("environment")) {
        read_environment(*v, "environment", folder, m.environment);
    }
    if (const json* v = f.find("timeline")) m.timeline = read_timeline(*v, "timeline");
    validate_mission(m);
    return m;
}

Mission edit_follower(const Mission& base, std::size_t index, const nlohmann::json& fields) {
    Mission m = base;
    read_follower(fields, index_path("vehicles.followers", index), m.vehicles.followers.at(index));
    validate_mission(m);
    return m;
}

Mission mission_from_text(std::string_view text, const std::string& source,
                          const MissionSourceReader& read) {
    json doc = parse_mission_text(text, source);
    if (read) doc = resolve_extends(std::move(doc), source, read);
    return mission_from_json(doc);
}

Mission load_mission_file(const std::string& path, const std::vector<MissionOverride>& overrides) {
    std::string text;
    try {
        text = read_regular_file(path, kMaxMissionFileBytes, "mission");
    } catch (const FileRefused& e) {
        refuse(path, e.what());
    }
    // Its identity in the chain is the canonical path, so that a cycle is found however the
    // files spell each other.
    std::error_code ec;
    const std::filesystem::path canonical = std::filesystem::weakly_canonical(path, ec);
    json doc = resolve_extends(parse_mission_text(text, path), ec ? path : canonical.string(),
                               file_source_reader());
    apply_overrides(doc, overrides);
    read_path_samples_file(doc, path);
    // A gridded current's file is read from beside the mission.
    std::string folder = std::filesystem::path(path).parent_path().string();
    if (folder.empty()) folder = ".";
    return mission_from_json(doc, folder);
}

}  // namespace shoal
