#include "study/sweep_spec.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include "sim/engine/leader.hpp"
#include "sim/io/file_rules.hpp"
#include "sim/mission/json_path.hpp"
#include "sim/mission/mission_json.hpp"
#include "study/sweep_rng.hpp"
#include "study/sweep_row.hpp"

namespace shoal {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// A malformed path in a spec is the spec's error.
json::json_pointer path_pointer(const std::string& path) {
    try {
        return json_path_pointer(path);
    } catch (const std::invalid_argument& e) {
        throw SweepError(e.what());
    }
}

// Points a spec may expand to (kMaxSweepPoints, study/sweep_spec.hpp).
constexpr long kMaxPoints = kMaxSweepPoints;

[[noreturn]] void refuse(const std::string& where, const std::string& what) {
    throw SweepError(where + ": " + what);
}

void only_keys(const json& j, const std::string& where, const std::set<std::string>& allowed) {
    if (!j.is_object()) refuse(where, "must be an object");
    for (const auto& [k, v] : j.items()) {
        if (!allowed.count(k)) {
            std::string list;
            for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
            refuse(where + "." + k, "unknown key (expected one of: " + list + ")");
        }
    }
}

double spec_number(const json& j, const std::string& where) {
    if (!j.is_number()) refuse(where, "must be a number");
    const double x = j.get<double>();
    if (!std::isfinite(x)) refuse(where, "must be finite");
    return x;
}

long integer(const json& j, const std::string& where, long lo, long hi) {
    if (!j.is_number_integer()) refuse(where, "must be an integer");
    const long long x = j.get<long long>();
    if (x < lo || x > hi)
        refuse(where, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return static_cast<long>(x);
}

// linspace / logspace: {"from", "to", "count"}.
void read_interval(SweepAxis& a, const json& j, const std::string& where, bool log) {
    only_keys(j, where, {"from", "to", "count"});
    for (const char* k : {"from", "to", "count"}) {
        if (!j.contains(k)) refuse(where + "." + k, "missing");
    }
    a.from = spec_number(j.at("from"), where + ".from");
    a.to = spec_number(j.at("to"), where + ".to");
    const long count = integer(j.at("count"), where + ".count", 0, kMaxPoints);
    if (count == 0) refuse(where + ".count", "an empty axis (count 0): give at least one value");
    if (log && (a.from <= 0 || a.to <= 0)) refuse(where, "logspace needs from > 0 and to > 0");
    for (long k = 0; k < count; ++k) {
        const double f = count == 1 ? 0.0 : double(k) / double(count - 1);
        a.values.push_back(log ? a.from * std::pow(a.to / a.from, f)
                               : a.from + f * (a.to - a.from));
    }
    a.values.front() = a.from;  // exact end points, whatever the rounding
    if (count > 1) a.values.back() = a.to;
}

// range: {"from", "to", "step"} of integers, both ends included.
void read_range(SweepAxis& a, const json& j, const std::string& where) {
    only_keys(j, where, {"from", "to", "step"});
    constexpr long big = 1L << 53;
    if (!j.contains("from") || !j.contains("to")) refuse(where, "needs from and to");
    const long from = integer(j.at("from"), where + ".from", -big, big);
    const long to = integer(j.at("to"), where + ".to", -big, big);
    const long step = j.contains("step") ? integer(j.at("step"), where + ".step", 1, big) : 1;
    if (to < from)
        refuse(where,
               "an empty axis (to " + std::to_string(to) + " < from " + std::to_string(from) + ")");
    if ((to - from) / step >= kMaxPoints)
        refuse(where, "more than " + std::to_string(kMaxPoints) + " values");
    for (long x = from; x <= to; x += step) a.values.push_back(x);
    a.from = double(from);
    a.to = double(to);
}

std::string default_name(const std::string& path) {
    std::string last = path.substr(path.find_last_of('.') + 1);
    return last.substr(0, last.find('['));
}

SweepAxis read_axis(const json& j, const std::string& where, const json& base) {
    only_keys(j, where, {"name", "path", "values", "linspace", "logspace", "range", "scatter"});
    SweepAxis a;
    if (j.contains("scatter")) {
        const std::string sw = where + ".scatter";
        only_keys(j.at("scatter"), sw, {"position", "angle"});
        if (j.contains("path"))
            refuse(where, "a scatter axis sets the followers' initial states; it takes no path");
        if (j.contains("linspace") || j.contains("logspace"))
            refuse(where, "a scatter axis's values are seeds: use values or range");
        if (base.at("vehicles").contains("fleet") && !base.at("vehicles").at("fleet").is_null()) {
            refuse(
                sw,
                "the base mission is a generated fleet: sweep vehicles.fleet.scatter.seed instead");
        }
        a.scatter = true;
        a.scatter_position = j.at("scatter").contains("position")
                                 ? spec_number(j.at("scatter").at("position"), sw + ".position")
                                 : 0.0;
        a.scatter_angle = j.at("scatter").contains("angle")
                              ? spec_number(j.at("scatter").at("angle"), sw + ".angle")
                              : 0.0;
        if (a.scatter_position < 0 || a.scatter_angle < 0)
            refuse(sw, "position and angle must be >= 0");
        a.name = j.value("name", std::string("scatter"));
    }
    if (j.contains("path")) {
        if (!j.at("path").is_string()) refuse(where + ".path", "must be a string");
        a.path = j.at("path").get<std::string>();
        if (!base.contains(path_pointer(a.path))) {
            refuse(where + ".path",
                   "'" + a.path + "' is not a field of the base mission (see docs/missions.md)");
        }
    }
    if (j.contains("name")) {
        if (!j.at("name").is_string() || j.at("name").get<std::string>().empty()) {
            refuse(where + ".name", "must be a non-empty string");
        }
        a.name = j.at("name").get<std::string>();
    } else if (!a.path.empty()) {
        a.name = default_name(a.path);
    } else if (!a.scatter) {
        refuse(where,
               "needs a path (the mission field it sets) or a name (a parameter of \"set\")");
    }
    for (char c : a.name) {
        if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) {
            refuse(where + ".name", "'" + a.name + "': use letters, digits, '_', '-' and '.' only");
        }
    }
    int kinds = 0;
    for (const char* k : {"values", "linspace", "logspace", "range"})
        kinds += j.contains(k) ? 1 : 0;
    if (kinds != 1) refuse(where, "needs exactly one of values, linspace, logspace, range");
    if (j.contains("values")) {
        a.kind = AxisKind::list;
        if (!j.at("values").is_array()) refuse(where + ".values", "must be an array");
        if (j.at("values").empty())
            refuse(where + ".values", "an empty axis: give at least one value");
        for (const auto& v : j.at("values")) a.values.push_back(v);
    } else if (j.contains("linspace")) {
        a.kind = AxisKind::linspace;
        read_interval(a, j.at("linspace"), where + ".linspace", false);
    } else if (j.contains("logspace")) {
        a.kind = AxisKind::logspace;
        read_interval(a, j.at("logspace"), where + ".logspace", true);
    } else {
        a.kind = AxisKind::range;
        read_range(a, j.at("range"), where + ".range");
    }
    if (a.scatter) {
        for (const auto& v : a.values) {
            if (!v.is_number_integer() || v.get<long long>() < 0)
                refuse(where, "a scatter axis's values are seeds: non-negative integers");
        }
    }
    return a;
}

SweepSampler read_sampler(const json& j) {
    SweepSampler s;
    if (j.is_string()) {
        if (j.get<std::string>() != "grid")
            refuse("sampler",
                   "a bare sampler must be \"grid\"; random samplers need count and seed");
        return s;
    }
    only_keys(j, "sampler", {"kind", "count", "seed"});
    const std::string kind = j.value("kind", std::string("grid"));
    if (kind == "grid") {
        s.kind = SamplerKind::grid;
        if (j.contains("count"))
            refuse("sampler.count", "a grid takes every combination; count is for random samplers");
        return s;
    }
    if (kind == "random") {
        s.kind = SamplerKind::random;
    } else if (kind == "latin-hypercube") {
        s.kind = SamplerKind::latin_hypercube;
    } else {
        refuse("sampler.kind", "'" + kind + "' (expected grid, random or latin-hypercube)");
    }
    if (!j.contains("count")) refuse("sampler.count", "missing (how many points to draw)");
    s.count = integer(j.at("count"), "sampler.count", 1, kMaxPoints);
    if (j.contains("seed")) {
        if (!j.at("seed").is_number_integer() || j.at("seed").get<long long>() < 0)
            refuse("sampler.seed", "must be a non-negative integer");
        s.seed = j.at("seed").get<std::uint64_t>();
    }
    return s;
}

// The axis names a "set" template uses: "{c} + {a}*sin(0.1*pi*t)" -> {c, a}.
std::vector<std::string> template_names(const std::string& text, const std::string& where) {
    std::vector<std::string> names;
    for (std::size_t k = 0; (k = text.find('{', k)) != std::string::npos;) {
        const std::size_t end = text.find('}', k);
        if (end == std::string::npos) refuse(where, "unclosed '{' in \"" + text + "\"");
        names.push_back(text.substr(k + 1, end - k - 1));
        k = end + 1;
    }
    return names;
}

// Every follower at its slot p_0(0) + o_i plus a seeded uniform draw (a scatter axis).
void scatter_followers(json& doc, const SweepAxis& a, std::uint64_t seed) {
    LeaderSpec leader;
    leader.radius = doc.at("leader").at("radius").get<double>();
    leader.omega = doc.at("leader").at("omega").get<double>();
    leader.climb = doc.at("leader").at("climb").get<double>();
    const Vec5 p0 = leader_state(leader, 0.0).p;
    SweepRng rng(seed);
    for (auto& f : doc.at("vehicles").at("followers")) {
        for (int k = 0; k < 5; ++k) {
            const double amplitude = k < 3 ? a.scatter_position : a.scatter_angle;
            f["eta"][k] =
                p0[k] + f.at("offset")[k].get<double>() + amplitude * (2.0 * rng.uniform() - 1.0);
        }
    }
}

std::string fill_template(std::string text, const SweepSpec& spec, const SweepPoint& p) {
    for (std::size_t a = 0; a < spec.axes.size(); ++a) {
        const std::string key = "{" + spec.axes[a].name + "}";
        for (std::size_t k; (k = text.find(key)) != std::string::npos;)
            text.replace(k, key.size(), value_text(p.values[a]));
    }
    return text;
}

}  // namespace

std::string value_text(const json& v) {
    return v.is_string() ? v.get<std::string>() : v.dump();
}

json merge_patch_between(const json& from, const json& to) {
    if (!from.is_object() || !to.is_object()) return to;
    json patch = json::object();
    for (const auto& [k, v] : to.items()) {
        if (!from.contains(k)) {
            patch[k] = v;
        } else if (from.at(k) != v) {
            patch[k] = merge_patch_between(from.at(k), v);
        }
    }
    for (const auto& [k, v] : from.items()) {
        if (!to.contains(k)) patch[k] = nullptr;
    }
    return patch;
}

SweepSpec sweep_spec_from_json(const json& j, const std::string& file) {
    only_keys(
        j, "spec",
        {"name", "description", "base", "t_end", "sampler", "axes", "set", "invalid", "report"});
    SweepSpec s;
    s.file = file;
    s.source = j;
    s.name = j.value("name", fs::path(file).stem().string());
    s.description = j.value("description", std::string());
    if (!j.contains("base") || !j.at("base").is_string())
        refuse("base", "missing: the base mission's file, relative to the spec");
    s.base_file = j.at("base").get<std::string>();
    const fs::path base_path = fs::path(file).parent_path() / s.base_file;
    try {
        s.base = mission_to_json(load_mission_file(base_path.string()));
    } catch (const std::exception& e) {
        refuse("base", base_path.string() + ": " + e.what());
    }
    if (j.contains("t_end")) {
        s.t_end = spec_number(j.at("t_end"), "t_end");
        if (*s.t_end <= 0) refuse("t_end", "must be > 0");
    }
    if (j.contains("sampler")) s.sampler = read_sampler(j.at("sampler"));
    if (!j.contains("axes") || !j.at("axes").is_array() || j.at("axes").empty()) {
        refuse("axes", "missing or empty: give at least one axis");
    }
    std::set<std::string> names;
    for (std::size_t k = 0; k < j.at("axes").size(); ++k) {
        SweepAxis a = read_axis(j.at("axes")[k], "axes[" + std::to_string(k) + "]", s.base);
        const std::string where = "axes[" + std::to_string(k) + "].name";
        if (!names.insert(a.name).second) refuse(where, "'" + a.name + "' names two axes");
        if (is_row_column(a.name) && !(a.name == "seed" && a.path == "seed")) {
            refuse(where, "'" + a.name + "' is a runs.csv column; name the axis otherwise");
        }
        s.axes.push_back(std::move(a));
    }
    std::set<std::string> used;
    if (j.contains("set") && !j.at("set").is_object())
        refuse("set", "must be an object of path: value");
    const json set = j.value("set", json::object());
    for (const auto& [path, value] : set.items()) {
        const std::string where = "set." + path;
        if (!s.base.contains(path_pointer(path)))
            refuse(where, "'" + path + "' is not a field of the base mission");
        if (value.is_string()) {
            for (const auto& n : template_names(value.get<std::string>(), where)) {
                if (!names.count(n)) refuse(where, "{" + n + "} names no axis");
                used.insert(n);
            }
        }
        s.set[path] = value;
    }
    for (const auto& a : s.axes) {
        if (a.path.empty() && !a.scatter && !used.count(a.name))
            refuse("axes", "'" + a.name + "' has no path and no \"set\" template uses it");
    }
    const std::string invalid = j.value("invalid", std::string("refuse"));
    if (invalid != "refuse" && invalid != "record")
        refuse("invalid", "'" + invalid + "' (expected refuse or record)");
    s.record_invalid = invalid == "record";
    if (j.contains("report")) {
        if (!j.at("report").is_object()) refuse("report", "must be an object");
        s.report = j.at("report");
    }
    if (s.sampler.kind == SamplerKind::grid) {
        double total = 1;
        for (const auto& a : s.axes) total *= double(a.values.size());
        if (total > double(kMaxPoints))
            refuse("axes", "the grid has more than " + std::to_string(kMaxPoints) + " points");
    }
    return s;
}

SweepSpec load_sweep_spec(const std::string& file) {
    std::string text;
    try {
        text = read_regular_file(file, kMaxSweepSpecBytes, "sweep spec");
    } catch (const FileRefused& e) {
        throw SweepError(e.what());
    }
    json j;
    try {
        j = json::parse(text);
    } catch (const json::exception& e) {
        // parse_error for syntax, out_of_range for numbers such as 1e400.
        throw SweepError(file + ": not JSON: " + e.what());
    }
    try {
        return sweep_spec_from_json(j, file);
    } catch (const SweepError& e) {
        throw SweepError(file + ": " + e.what());
    }
}

std::vector<SweepPoint> expand_points(const SweepSpec& spec) {
    const std::size_t n_axes = spec.axes.size();
    std::vector<std::vector<json>> rows;
    if (spec.sampler.kind == SamplerKind::grid) {
        std::size_t total = 1;
        for (const auto& a : spec.axes) total *= a.values.size();
        for (std::size_t k = 0; k < total; ++k) {
            std::vector<json> v(n_axes);
            std::size_t rest = k;
            for (std::size_t a = n_axes; a-- > 0;) {
                v[a] = spec.axes[a].values[rest % spec.axes[a].values.size()];
                rest /= spec.axes[a].values.size();
            }
            rows.push_back(std::move(v));
        }
    } else {
        const long count = spec.sampler.count;
        SweepRng rng(spec.sampler.seed);
        // Latin hypercube: per axis, one stratum of [0, 1) per point, in a random order.
        std::vector<std::vector<long>> strata(n_axes);
        if (spec.sampler.kind == SamplerKind::latin_hypercube) {
            for (auto& s : strata) {
                s.resize(count);
                for (long k = 0; k < count; ++k) s[k] = k;
                for (long k = count - 1; k > 0; --k) std::swap(s[k], s[rng.below(k + 1)]);
            }
        }
        for (long k = 0; k < count; ++k) {
            std::vector<json> v(n_axes);
            for (std::size_t a = 0; a < n_axes; ++a) {
                const SweepAxis& ax = spec.axes[a];
                const double u = spec.sampler.kind == SamplerKind::latin_hypercube
                                     ? (double(strata[a][k]) + rng.uniform()) / double(count)
                                     : rng.uniform();
                if (ax.kind == AxisKind::linspace) {
                    v[a] = ax.from + u * (ax.to - ax.from);
                } else if (ax.kind == AxisKind::logspace) {
                    v[a] = std::exp(std::log(ax.from) + u * (std::log(ax.to) - std::log(ax.from)));
                } else {
                    const std::size_t n = ax.values.size();
                    v[a] = ax.values[std::min(n - 1, static_cast<std::size_t>(u * double(n)))];
                }
            }
            rows.push_back(std::move(v));
        }
    }
    std::vector<SweepPoint> points;
    points.reserve(rows.size());
    for (std::size_t k = 0; k < rows.size(); ++k) {
        SweepPoint p;
        p.index = static_cast<long>(k);
        p.values = std::move(rows[k]);
        json doc = spec.base;
        if (spec.t_end) doc["time"]["end"] = *spec.t_end;
        for (const auto& [path, value] : spec.set) {
            doc[path_pointer(path)] =
                value.is_string() ? json(fill_template(value.get<std::string>(), spec, p)) : value;
        }
        for (std::size_t a = 0; a < n_axes; ++a) {
            if (!spec.axes[a].path.empty()) doc[path_pointer(spec.axes[a].path)] = p.values[a];
        }
        for (std::size_t a = 0; a < n_axes;
             ++a) {  // after the others: the slots may move with them
            if (spec.axes[a].scatter)
                scatter_followers(doc, spec.axes[a], p.values[a].get<std::uint64_t>());
        }
        p.patch = merge_patch_between(spec.base, doc);
        points.push_back(std::move(p));
    }
    return points;
}

json point_mission_json(const SweepSpec& spec, const SweepPoint& point) {
    json doc = spec.base;
    doc.merge_patch(point.patch);
    return doc;
}

std::string describe_point(const SweepSpec& spec, const SweepPoint& point) {
    std::string text;
    for (std::size_t a = 0; a < spec.axes.size(); ++a) {
        text += (a ? ", " : "") + spec.axes[a].name + " = " + value_text(point.values[a]);
    }
    return text;
}

Mission point_mission(const SweepSpec& spec, const SweepPoint& point) {
    try {
        return mission_from_json(point_mission_json(spec, point));
    } catch (const MissionError& e) {
        std::string axis;
        auto under = [&](const std::string& path) {
            return !path.empty() && (e.path() == path || e.path().rfind(path + ".", 0) == 0 ||
                                     e.path().rfind(path + "[", 0) == 0);
        };
        for (const auto& a : spec.axes) {
            if (under(a.path)) axis = "axis " + a.name + ", ";
        }
        for (const auto& [path, value] : spec.set) {
            if (under(path)) axis = "set " + path + ", ";
        }
        throw SweepError("point " + std::to_string(point.index) + " (" +
                         describe_point(spec, point) + "): " + axis + e.path() + ": " + e.reason());
    } catch (const std::exception& e) {
        throw SweepError("point " + std::to_string(point.index) + " (" +
                         describe_point(spec, point) + "): " + e.what());
    }
}

}  // namespace shoal
