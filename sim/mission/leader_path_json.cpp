// The leader's section in JSON (docs/missions.md, "Leader paths"): the spiral's fields, and
// leader.path with its plain fields (sim/mission/mission_fields.hpp) and its lists: waypoints
// as [x, y, z] or [x, y, z, speed], the lawnmower's origin [x, y], samples as [t, x, y, z] rows
// (inline, or read from a CSV file when a mission file is loaded).
#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>

#include "sim/engine/leader.hpp"
#include "sim/io/file_rules.hpp"
#include "sim/mission/json_fields.hpp"
#include "sim/mission/mission_field_visitors.hpp"
#include "sim/mission/mission_sections.hpp"

namespace shoal {

namespace {

using nlohmann::json;

// A samples file holds at most kMaxPathPoints rows of four numbers.
constexpr std::size_t kMaxPathFileBytes = std::size_t{4} << 20;
constexpr Range kCoordinate = within(-1e6, 1e6);
constexpr Range kLegSpeed = positive_up_to(100.0);

std::vector<double> read_number_list(const json& v, const std::string& path, std::size_t least,
                                     std::size_t most, const char* form) {
    if (!v.is_array() || v.size() < least || v.size() > most) {
        refuse(path, std::string("expected ") + form + ", got " + describe(v));
    }
    std::vector<double> out;
    for (std::size_t k = 0; k < v.size(); ++k)
        out.push_back(read_number(v[k], index_path(path, k)));
    return out;
}

const json& read_list(const json& v, const std::string& path) {
    read_array(v, path);
    if (v.size() > static_cast<std::size_t>(kMaxPathPoints)) {
        refuse(path, "at most " + std::to_string(kMaxPathPoints) + " entries, got " +
                         std::to_string(v.size()));
    }
    return v;
}

void read_leader_path(const json& j, const std::string& path, LeaderPathSpec& s) {
    const Fields f = section_object(j, path, s, {"waypoints", "origin", "samples"});
    read_section(f, s);
    if (const json* list = f.find("waypoints")) {
        const std::string at = f.path("waypoints");
        read_list(*list, at);
        s.waypoints.clear();
        for (std::size_t k = 0; k < list->size(); ++k) {
            const auto x = read_number_list((*list)[k], index_path(at, k), 3, 4,
                                            "[x, y, z] or [x, y, z, speed]");
            Waypoint w{x[0], x[1], x[2], std::nullopt};
            if (x.size() == 4) w.speed = x[3];
            s.waypoints.push_back(w);
        }
    }
    if (const json* origin = f.find("origin")) {
        const auto x = read_number_list(*origin, f.path("origin"), 2, 2, "[x, y]");
        s.origin = {x[0], x[1]};
    }
    if (const json* list = f.find("samples")) {
        const std::string at = f.path("samples");
        read_list(*list, at);
        s.samples.clear();
        for (std::size_t k = 0; k < list->size(); ++k) {
            const auto x = read_number_list((*list)[k], index_path(at, k), 4, 4, "[t, x, y, z]");
            s.samples.push_back({x[0], x[1], x[2], x[3]});
        }
    }
}

// Rows "t,x,y,z"; blank lines, lines starting with '#' and a first line that is not numbers
// (a header) are skipped.
json samples_from_csv(const std::string& text, const std::string& file) {
    json rows = json::array();
    std::istringstream in(text);
    std::string line;
    std::size_t number = 0;
    while (std::getline(in, line)) {
        ++number;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (line.find_first_not_of(" \t") == std::string::npos || line[0] == '#') continue;
        std::istringstream fields(line);
        std::string cell;
        json row = json::array();
        bool numeric = true;
        while (std::getline(fields, cell, ',')) {
            char* end = nullptr;
            const double v = std::strtod(cell.c_str(), &end);
            while (end != nullptr && (*end == ' ' || *end == '\t')) ++end;
            if (end == cell.c_str() || (end != nullptr && *end != '\0') || !std::isfinite(v)) {
                numeric = false;
                break;
            }
            row.push_back(v);
        }
        if (!numeric && rows.empty() && number == 1) continue;  // a header
        if (!numeric || row.size() != 4) {
            throw FileRefused(file + ": line " + std::to_string(number) +
                              " is not four numbers t,x,y,z");
        }
        if (rows.size() >= static_cast<std::size_t>(kMaxPathPoints)) {
            throw FileRefused(file + ": more than " + std::to_string(kMaxPathPoints) + " samples");
        }
        rows.push_back(std::move(row));
    }
    return rows;
}

void check_number(double x, const Range& r, const std::string& path, std::string_view unit) {
    if (!std::isfinite(x) || !r.contains(x)) {
        refuse(path, "must be " + describe_range(r, unit) + ", got " + format_number(x));
    }
}

}  // namespace

void read_leader(const json& j, const std::string& path, LeaderSpec& l) {
    const Fields f = section_object(j, path, l, {"path"});
    read_section(f, l);
    if (const json* p = f.find("path")) read_leader_path(*p, f.path("path"), l.path);
}

template <class Json>
Json leader_json(const LeaderSpec& l) {
    Json j;
    write_section(j, l);
    Json& path = j["path"];
    write_section(path, l.path);
    path["waypoints"] = Json::array();
    for (const Waypoint& w : l.path.waypoints) {
        Json row = Json::array({w.x, w.y, w.z});
        if (w.speed) row.push_back(*w.speed);
        path["waypoints"].push_back(std::move(row));
    }
    path["origin"] = Json::array({l.path.origin[0], l.path.origin[1]});
    path["samples"] = Json::array();
    for (const PathSample& s : l.path.samples) {
        path["samples"].push_back(Json::array({s.t, s.x, s.y, s.z}));
    }
    return j;
}

template json leader_json<json>(const LeaderSpec&);
template nlohmann::ordered_json leader_json<nlohmann::ordered_json>(const LeaderSpec&);

void read_path_samples_file(json& doc, const std::string& mission_file) {
    if (!doc.is_object()) return;
    const auto leader = doc.find("leader");
    if (leader == doc.end() || !leader->is_object()) return;
    const auto path = leader->find("path");
    if (path == leader->end() || !path->is_object()) return;
    const auto file = path->find("file");
    if (file == path->end() || !file->is_string() || file->get<std::string>().empty()) return;
    if (path->contains("samples")) return;  // written inline: the file only says where from
    const std::filesystem::path name(file->get<std::string>());
    for (const auto& part : name) {
        if (name.is_absolute() || part == "..") {
            refuse("leader.path.file",
                   "a samples file is named relative to the mission's folder "
                   "and inside it, got \"" +
                       name.string() + "\"");
        }
    }
    const std::string full =
        (std::filesystem::path(mission_file).parent_path() / name).lexically_normal().string();
    try {
        (*path)["samples"] = samples_from_csv(
            read_regular_file(full, kMaxPathFileBytes, "samples file"), name.string());
    } catch (const FileRefused& e) {
        refuse("leader.path.file", e.what());
    }
}

void validate_leader_path(const LeaderSpec& l, double duration) {
    const LeaderPathSpec& s = l.path;
    const std::string path = "leader.path";
    check_ranges(s, path);
    switch (s.kind) {
        case PathKind::spiral:
            return;
        case PathKind::waypoints:
            if (s.waypoints.size() < 2) {
                refuse(path + ".waypoints", "a waypoint route needs at least two waypoints, got " +
                                                std::to_string(s.waypoints.size()));
            }
            for (std::size_t k = 0; k < s.waypoints.size(); ++k) {
                const Waypoint& w = s.waypoints[k];
                const std::string at = index_path(path + ".waypoints", k);
                for (const auto& [x, i] :
                     {std::pair{w.x, 0}, std::pair{w.y, 1}, std::pair{w.z, 2}}) {
                    check_number(x, kCoordinate, index_path(at, std::size_t(i)), "m");
                }
                if (w.speed) check_number(*w.speed, kLegSpeed, index_path(at, 3), "m/s");
            }
            break;
        case PathKind::lawnmower:
            for (std::size_t k = 0; k < 2; ++k) {
                check_number(s.origin[k], kCoordinate, index_path(path + ".origin", k), "m");
            }
            break;
        case PathKind::expression:
            break;
        case PathKind::samples:
            if (s.samples.size() < 2) {
                refuse(path + ".samples",
                       "at least two samples [t, x, y, z] are needed, got " +
                           std::to_string(s.samples.size()) +
                           (s.file.empty() ? ""
                                           : " (file \"" + s.file +
                                                 "\" is read only when a mission file "
                                                 "is loaded from disk)"));
            }
            for (std::size_t k = 0; k < s.samples.size(); ++k) {
                const PathSample& p = s.samples[k];
                const std::string at = index_path(path + ".samples", k);
                check_number(p.t, within(-kMaxRunSeconds, kMaxRunSeconds), index_path(at, 0), "s");
                for (const auto& [x, i] :
                     {std::pair{p.x, 1}, std::pair{p.y, 2}, std::pair{p.z, 3}}) {
                    check_number(x, kCoordinate, index_path(at, std::size_t(i)), "m");
                }
                if (k > 0 && !(p.t > s.samples[k - 1].t)) {
                    refuse(index_path(at, 0),
                           "sample times must increase strictly: " + format_number(p.t) +
                               " s does not follow " + format_number(s.samples[k - 1].t) + " s");
                }
            }
            break;
    }
    try {
        (void)LeaderPath(l, duration);
    } catch (const PathError& e) {
        refuse(child_path(path, e.field), e.what());
    }
}

}  // namespace shoal
