// A generated fleet in JSON (vehicles.fleet, docs/missions.md): the recipe, expanded into the
// followers when read, and written back as the recipe plus the followers that differ from it.
#include <set>
#include <string>
#include <vector>

#include "sim/mission/formation.hpp"
#include "sim/mission/json_fields.hpp"
#include "sim/mission/mission_field_visitors.hpp"
#include "sim/mission/mission_sections.hpp"

namespace shoal {

namespace {

using nlohmann::json;

void read_optional_vec5(const Fields& s, std::string_view key, std::optional<Vec5Array>& out) {
    if (const json* v = s.find(key)) {
        out = v->is_null() ? std::nullopt : std::optional(read_vec5(*v, s.path(key)));
    }
}

// Each override names its follower (1-based) and the fields that differ from the recipe.
void apply_follower_overrides(const json& list, const std::string& path,
                              std::vector<FollowerSpec>& out) {
    read_array(list, path);
    std::set<int> seen;
    for (std::size_t k = 0; k < list.size(); ++k) {
        const std::string at = index_path(path, k);
        const Fields s(list[k], at, {"follower", "name", "eta", "nu", "offset"});
        const json* number = s.find("follower");
        if (number == nullptr) refuse(at, "an override names its follower (1..count)");
        const int i = read_int(*number, s.path("follower"));
        if (i < 1 || i > static_cast<int>(out.size())) {
            refuse(s.path("follower"), "must be a follower number 1.." +
                                           std::to_string(out.size()) + ", got " +
                                           std::to_string(i));
        }
        if (!seen.insert(i).second) {
            refuse(s.path("follower"), "follower " + std::to_string(i) + " is overridden twice");
        }
        FollowerSpec& f = out[static_cast<std::size_t>(i - 1)];
        s.string("name", f.name);
        s.vec5("eta", f.eta);
        s.vec5("nu", f.nu);
        s.vec5("offset", f.offset);
    }
}

template <class Json>
Json optional_vec5_json(const std::optional<Vec5Array>& v) {
    return v ? Json(*v) : Json(nullptr);
}

}  // namespace

void read_fleet(const json& j, const std::string& path, const LeaderSpec& leader, VehiclesSpec& v) {
    const Fields f(j, path, {"count", "name_prefix", "formation", "start", "scatter", "overrides"});
    const json* count_json = f.find("count");
    if (count_json == nullptr) refuse(f.path("count"), "a fleet needs its number of followers");
    const int count = read_int(*count_json, f.path("count"));
    if (count < 1 || count > kMaxFollowers) {
        refuse(f.path("count"),
               "must be 1.." + std::to_string(kMaxFollowers) + ", got " + std::to_string(count));
    }
    FleetSpec fleet;
    f.string("name_prefix", fleet.name_prefix);
    // Checked before the names are made: count times a long prefix would be a small document
    // that expands without bound.
    if (fleet.name_prefix.size() + kMaxFollowerNumberDigits > kMaxNameBytes)
        refuse(f.path("name_prefix"), "a name prefix is at most " +
                                          std::to_string(kMaxNameBytes - kMaxFollowerNumberDigits) +
                                          " bytes (a follower's name, with its number, at most " +
                                          std::to_string(kMaxNameBytes) + "), got " +
                                          std::to_string(fleet.name_prefix.size()));
    if (const json* v = f.find("formation")) read_plain(*v, f.path("formation"), fleet.formation);
    if (const json* v = f.find("start")) {
        const Fields s(*v, f.path("start"), {"eta", "nu"});
        read_optional_vec5(s, "eta", fleet.start_eta);
        read_optional_vec5(s, "nu", fleet.start_nu);
    }
    if (const json* v = f.find("scatter")) read_plain(*v, f.path("scatter"), fleet.scatter);
    v.followers = generate_fleet(fleet, count, leader);
    if (const json* list = f.find("overrides"))
        apply_follower_overrides(*list, f.path("overrides"), v.followers);
    v.fleet = fleet;
}

template <class Json>
Json fleet_json(const VehiclesSpec& v, const LeaderSpec& leader) {
    const FleetSpec& fleet = *v.fleet;
    const int count = static_cast<int>(v.followers.size());
    Json j;
    j["count"] = count;
    j["name_prefix"] = fleet.name_prefix;
    write_section(j["formation"], fleet.formation);
    j["start"]["eta"] = optional_vec5_json<Json>(fleet.start_eta);
    j["start"]["nu"] = optional_vec5_json<Json>(fleet.start_nu);
    write_section(j["scatter"], fleet.scatter);
    // What an edit changed since the fleet was generated: only those followers, only those fields.
    const std::vector<FollowerSpec> generated = generate_fleet(fleet, count, leader);
    j["overrides"] = Json::array();
    for (std::size_t i = 0; i < v.followers.size(); ++i) {
        const FollowerSpec &is = v.followers[i], &was = generated[i];
        Json o;
        if (is.name != was.name) o["name"] = is.name;
        if (is.eta != was.eta) o["eta"] = is.eta;
        if (is.nu != was.nu) o["nu"] = is.nu;
        if (is.offset != was.offset) o["offset"] = is.offset;
        if (o.empty()) continue;
        Json entry;
        entry["follower"] = i + 1;
        for (auto it = o.begin(); it != o.end(); ++it) entry[it.key()] = it.value();
        j["overrides"].push_back(std::move(entry));
    }
    return j;
}

template json fleet_json<json>(const VehiclesSpec&, const LeaderSpec&);
template nlohmann::ordered_json fleet_json<nlohmann::ordered_json>(const VehiclesSpec&,
                                                                   const LeaderSpec&);

}  // namespace shoal
