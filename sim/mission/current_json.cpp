// environment.current in mission files: read (a gridded field from its CSV file beside the
// mission, or inline), written back, and validated. The field itself is sim/engine/current.*.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include "sim/engine/expression.hpp"
#include "sim/io/file_rules.hpp"
#include "sim/mission/json_fields.hpp"
#include "sim/mission/mission_field_visitors.hpp"
#include "sim/mission/mission_sections.hpp"

namespace shoal {

namespace {

using nlohmann::json;

// A grid's CSV text: a header naming the columns (t optional), then one row per point.
CurrentGrid parse_grid(std::string_view text, const std::string& where) {
    std::vector<std::vector<double>> rows;
    std::vector<std::string> header;
    std::size_t line_no = 0;
    while (!text.empty()) {
        const std::size_t end = std::min(text.find('\n'), text.size());
        std::string_view line = text.substr(0, end);
        text.remove_prefix(std::min(end + 1, text.size()));
        ++line_no;
        if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
        if (line.empty()) continue;
        std::vector<std::string_view> cells;
        for (std::size_t a = 0;;) {
            const std::size_t b = std::min(line.find(',', a), line.size());
            std::string_view cell = line.substr(a, b - a);
            while (!cell.empty() && cell.front() == ' ') cell.remove_prefix(1);
            while (!cell.empty() && cell.back() == ' ') cell.remove_suffix(1);
            cells.push_back(cell);
            if (b == line.size()) break;
            a = b + 1;
        }
        const std::string at = where + " line " + std::to_string(line_no);
        if (header.empty()) {
            for (auto c : cells) header.emplace_back(c);
            const std::vector<std::string> steady = {"x", "y", "z", "north", "east", "down"};
            std::vector<std::string> timed = steady;
            timed.insert(timed.begin(), "t");
            if (header != steady && header != timed) {
                refuse(at, "the header must be x,y,z,north,east,down or t,x,y,z,north,east,down");
            }
            continue;
        }
        if (cells.size() != header.size()) {
            refuse(at, "expected " + std::to_string(header.size()) + " numbers, got " +
                           std::to_string(cells.size()));
        }
        std::vector<double> row(cells.size());
        for (std::size_t k = 0; k < cells.size(); ++k) {
            const auto [p, ec] =
                std::from_chars(cells[k].data(), cells[k].data() + cells[k].size(), row[k]);
            if (ec != std::errc() || p != cells[k].data() + cells[k].size() ||
                !std::isfinite(row[k])) {
                refuse(at, "column " + header[k] + " is not a finite number");
            }
        }
        if (row.size() == 6) row.insert(row.begin(), 0.0);
        rows.push_back(std::move(row));
    }
    if (rows.empty()) refuse(where, "holds no grid points");
    CurrentGrid g;
    std::vector<double>* axes[4] = {&g.t, &g.x, &g.y, &g.z};
    for (int a = 0; a < 4; ++a) {
        std::set<double> values;
        for (const auto& r : rows) values.insert(r[std::size_t(a)]);
        axes[a]->assign(values.begin(), values.end());
    }
    const std::size_t points = g.t.size() * g.x.size() * g.y.size() * g.z.size();
    if (points != rows.size()) {
        refuse(where, "is not a full regular grid: " + std::to_string(rows.size()) +
                          " rows for axes of " + std::to_string(g.t.size()) + " x " +
                          std::to_string(g.x.size()) + " x " + std::to_string(g.y.size()) + " x " +
                          std::to_string(g.z.size()) + " values");
    }
    g.velocity.assign(points, Vec3Array{});
    std::vector<char> seen(points, 0);
    for (const auto& r : rows) {
        std::size_t flat = 0;
        for (int a = 0; a < 4; ++a) {
            const auto& axis = *axes[a];
            flat = flat * axis.size() +
                   std::size_t(std::lower_bound(axis.begin(), axis.end(), r[std::size_t(a)]) -
                               axis.begin());
        }
        if (seen[flat]) refuse(where, "names one grid point twice");
        seen[flat] = 1;
        g.velocity[flat] = {r[4], r[5], r[6]};
    }
    return g;
}

std::vector<double> read_axis(const Fields& f, std::string_view key) {
    std::vector<double> out;
    if (const json* v = f.find(key)) {
        read_array(*v, f.path(key));
        for (std::size_t k = 0; k < v->size(); ++k)
            out.push_back(read_number((*v)[k], index_path(f.path(key), k)));
    }
    return out;
}

CurrentGrid read_inline_grid(const json& j, const std::string& path) {
    const Fields f(j, path, {"t", "x", "y", "z", "velocity"});
    CurrentGrid g;
    g.t = read_axis(f, "t");
    g.x = read_axis(f, "x");
    g.y = read_axis(f, "y");
    g.z = read_axis(f, "z");
    if (const json* v = f.find("velocity")) {
        read_array(*v, f.path("velocity"));
        for (std::size_t k = 0; k < v->size(); ++k)
            g.velocity.push_back(read_vec3((*v)[k], index_path(f.path("velocity"), k)));
    }
    return g;
}

// A grid file is named relative to the mission's folder and may not leave it (docs/security.md):
// a mission sent over the API has no folder, and must carry its grid inline.
std::string grid_file_path(const std::string& file, const std::string& folder,
                           const std::string& path) {
    const std::filesystem::path name(file);
    if (folder.empty()) {
        refuse(path,
               "a gridded current's file is read only beside a mission file; a mission "
               "given as JSON carries its grid inline (environment.current.grid)");
    }
    if (name.is_absolute() ||
        std::any_of(name.begin(), name.end(), [](const auto& part) { return part == ".."; })) {
        refuse(path, "must name a file in the mission's folder or below it, got \"" + file + "\"");
    }
    return (std::filesystem::path(folder) / name).string();
}

}  // namespace

void read_environment(const json& j, const std::string& path, const std::string& folder,
                      EnvironmentSpec& e) {
    const Fields f(j, path, {"current"});
    const json* c = f.find("current");
    if (c == nullptr) return;
    CurrentSpec& spec = e.current;
    const Fields cf = section_object(*c, f.path("current"), spec, {"profile", "grid"});
    read_section(cf, spec);
    if (const json* list = cf.find("profile")) {
        read_array(*list, cf.path("profile"));
        spec.profile.clear();
        for (std::size_t k = 0; k < list->size(); ++k) {
            CurrentLayer layer;
            read_plain((*list)[k], index_path(cf.path("profile"), k), layer);
            spec.profile.push_back(layer);
        }
    }
    if (const json* g = cf.find("grid"); g != nullptr && !g->is_null()) {
        spec.grid = read_inline_grid(*g, cf.path("grid"));
    } else if (spec.kind == CurrentKind::grid && !spec.file.empty()) {
        const std::string where = cf.path("file");
        const std::string file = grid_file_path(spec.file, folder, where);
        std::string text;
        try {
            text = read_regular_file(file, kMaxMissionFileBytes, "current grid");
        } catch (const FileRefused& err) {
            refuse(where, err.what());
        }
        spec.grid = parse_grid(text, file);
    }
}

template <class Json>
Json environment_json(const EnvironmentSpec& e) {
    Json j;
    Json& c = j["current"];
    write_section(c, e.current);
    c["profile"] = Json::array();
    for (const CurrentLayer& layer : e.current.profile) {
        Json l;
        write_section(l, layer);
        c["profile"].push_back(std::move(l));
    }
    c["grid"] = nullptr;
    const CurrentGrid& g = e.current.grid;
    if (!g.velocity.empty()) {
        c["grid"] = {{"t", g.t}, {"x", g.x}, {"y", g.y}, {"z", g.z}, {"velocity", g.velocity}};
    }
    return j;
}
template json environment_json<json>(const EnvironmentSpec&);
template nlohmann::ordered_json environment_json<nlohmann::ordered_json>(const EnvironmentSpec&);

void validate_current(const Mission& m) {
    const CurrentSpec& c = m.environment.current;
    const std::string path = "environment.current";
    check_ranges(c, path);
    for (std::size_t k = 0; k < c.profile.size(); ++k) {
        const std::string at = index_path(path + ".profile", k);
        check_ranges(c.profile[k], at);
        if (k > 0 && !(c.profile[k].depth > c.profile[k - 1].depth)) {
            refuse(at + ".depth",
                   "depths must increase strictly: " + format_number(c.profile[k].depth) +
                       " does not follow " + format_number(c.profile[k - 1].depth));
        }
    }
    if (c.kind == CurrentKind::profile && c.profile.empty()) {
        refuse(path + ".profile", "a profile current needs at least one depth");
    }
    const CurrentGrid& g = c.grid;
    if (c.kind == CurrentKind::grid) {
        if (g.velocity.empty()) refuse(path + ".file", "a grid current needs a file or a grid");
        const std::pair<const std::vector<double>*, const char*> axes[] = {
            {&g.t, "t"}, {&g.x, "x"}, {&g.y, "y"}, {&g.z, "z"}};
        std::size_t points = 1;
        for (const auto& [axis, name] : axes) {
            const std::string at = path + ".grid." + name;
            if (axis->empty()) refuse(at, "needs at least one value");
            for (std::size_t k = 0; k < axis->size(); ++k) {
                if (!std::isfinite((*axis)[k]) || (k > 0 && !((*axis)[k] > (*axis)[k - 1])))
                    refuse(index_path(at, k), "must be finite and strictly increasing");
            }
            points *= axis->size();
        }
        if (points != g.velocity.size()) {
            refuse(path + ".grid.velocity", "expected " + std::to_string(points) +
                                                " velocities (t x y z), got " +
                                                std::to_string(g.velocity.size()));
        }
        for (std::size_t k = 0; k < g.velocity.size(); ++k) {
            for (double v : g.velocity[k]) {
                if (!(std::abs(v) <= kMaxCurrentSpeed)) {
                    refuse(index_path(path + ".grid.velocity", k),
                           "must be within +-" + format_number(kMaxCurrentSpeed) + " m/s, got " +
                               format_number(v));
                }
            }
        }
    }
    if (c.kind == CurrentKind::expression) {
        const char* names[] = {"north", "east", "down"};
        const std::string* texts[] = {&c.north, &c.east, &c.down};
        for (int k = 0; k < 3; ++k) {
            try {
                PlaceExpression e(*texts[k]);
                // At the followers' starts, over the run's check times (the engine checks every
                // value it uses while it runs).
                for (const double t : expression_check_times(m)) {
                    for (const FollowerSpec& f : m.vehicles.followers) {
                        const double v = e(t, f.eta[0], f.eta[1], f.eta[2]);
                        if (!(std::abs(v) <= kMaxCurrentSpeed)) {
                            refuse(path + "." + names[k],
                                   "evaluates to " + format_number(v) +
                                       " m/s at t = " + format_number(t) + " s at " + f.name +
                                       "'s start; a " + "current must be within +-" +
                                       format_number(kMaxCurrentSpeed) + " m/s");
                        }
                    }
                    if (m.vehicles.followers.size() > 8) break;  // bounded for large fleets
                }
            } catch (const std::invalid_argument& err) {
                refuse(path + "." + names[k], err.what());
            } catch (const std::runtime_error& err) {
                if (dynamic_cast<const MissionError*>(&err)) throw;
                refuse(path + "." + names[k], err.what());
            }
        }
    }
}

}  // namespace shoal
