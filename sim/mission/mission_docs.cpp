#include "sim/mission/mission_docs.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "sim/io/durable_file.hpp"
#include "sim/io/file_rules.hpp"
#include "sim/mission/mission_field_visitors.hpp"

namespace shoal {

namespace {

using nlohmann::json;

std::string json_text(const json& v) {
    if (v.is_number_float()) return short_number_text(v.get<double>());
    if (v.is_array()) {
        std::string out = "[";
        for (std::size_t k = 0; k < v.size(); ++k) out += (k ? ", " : "") + json_text(v[k]);
        return out + "]";
    }
    return v.dump();
}

// A table cell: a '|' in the text (|tau|, |theta|) would end the cell, so it is escaped.
std::string cell(std::string_view text) {
    std::string out;
    for (const char c : text) {
        if (c == '|') out += '\\';
        out += c;
    }
    return out;
}

// One table row per field of a section, its default taken from a default-built section.
class TableRows {
  public:
    TableRows(std::string path, std::string& out) : path_(std::move(path)), out_(out) {}
    template <class T>
    void field(const FieldInfo& i, const T& x) {
        row(i, written(i, [&](auto& w) { w.field(i, x); }),
            ranged<T>() ? describe_range(i.range, "") : "");
    }
    template <class E, std::size_t N>
    void choice(const FieldInfo& i, const E& x, const std::array<Named<E>, N>& names) {
        std::string allowed;
        for (const auto& n : names) allowed += (allowed.empty() ? "" : ", ") + std::string(n.name);
        row(i, "`" + name_of(names, x) + "`", "one of " + allowed);
    }
    void forever(const FieldInfo& i, const double& x) {
        row(i, written(i, [&](auto& w) { w.forever(i, x); }), "a number or null (forever)");
    }
    template <class S>
    void section(const FieldInfo& i, const std::optional<S>& x) {
        row(i, written(i, [&](auto& w) { w.section(i, x); }), "an object or null");
    }

  private:
    // The default as the writer writes it.
    template <class Write>
    static std::string written(const FieldInfo& i, Write write) {
        json j;
        SectionWriter<json> w(j);
        write(w);
        return json_text(j[std::string(i.name)]);
    }
    template <class T>
    static constexpr bool ranged() {
        return std::is_same_v<T, double> || std::is_same_v<T, int> ||
               std::is_same_v<T, Vec5Array> || std::is_same_v<T, Vec3Array> ||
               std::is_same_v<T, std::optional<double>> ||
               std::is_same_v<T, std::optional<Vec5Array>>;
    }
    void row(const FieldInfo& i, const std::string& value, const std::string& allowed) {
        out_ += "| `" + child_path(path_, i.name) + "` | " + cell(value) + " | " + cell(i.unit) +
                " | " + cell(allowed) + " | " + cell(i.doc) + " |\n";
    }
    std::string path_;
    std::string& out_;
};

template <class S>
void rows(std::string& out, const std::string& path, const S& s) {
    TableRows t(path, out);
    visit_fields(s, t);
}

// OpenAPI 3.0 has no null type: a value that may be null is marked nullable.
json nullable(json schema) {
    schema["nullable"] = true;
    return schema;
}

template <class S>
json object_schema(const S& s, json extra = json::object());

// The schema of one field.
class SchemaProperties {
  public:
    explicit SchemaProperties(json& properties) : p_(properties) {}
    template <class T>
    void field(const FieldInfo& i, const T&) {
        json s = schema_of<T>(i.range);
        s["description"] =
            std::string(i.doc) + (i.unit.empty() ? "" : " (" + std::string(i.unit) + ")");
        p_[std::string(i.name)] = std::move(s);
    }
    template <class E, std::size_t N>
    void choice(const FieldInfo& i, const E&, const std::array<Named<E>, N>& names) {
        json e = json::array();
        for (const auto& n : names) e.push_back(std::string(n.name));
        p_[std::string(i.name)] = {{"enum", e}, {"description", std::string(i.doc)}};
    }
    void forever(const FieldInfo& i, const double& x) { field(i, std::optional(x)); }
    template <class S>
    void section(const FieldInfo& i, const std::optional<S>&) {
        json s = nullable(object_schema(S{}));
        s["description"] = std::string(i.doc);
        p_[std::string(i.name)] = std::move(s);
    }

    static json number(const Range& r) {
        json s = {{"type", "number"}};
        // OpenAPI 3.0's dialect: exclusiveMinimum is a flag beside minimum.
        if (std::isfinite(r.min)) s["minimum"] = r.min;
        if (std::isfinite(r.max)) s["maximum"] = r.max;
        if (std::isfinite(r.min) && r.min_open) s["exclusiveMinimum"] = true;
        if (std::isfinite(r.max) && r.max_open) s["exclusiveMaximum"] = true;
        return s;
    }
    template <class T>
    static json schema_of(const Range& r) {
        if constexpr (std::is_same_v<T, double>) {
            return number(r);
        } else if constexpr (std::is_same_v<T, int>) {
            json s = number(r);
            s["type"] = "integer";
            return s;
        } else if constexpr (std::is_same_v<T, unsigned long long>) {
            return {{"type", "integer"}, {"minimum", 0}};
        } else if constexpr (std::is_same_v<T, bool>) {
            return {{"type", "boolean"}};
        } else if constexpr (std::is_same_v<T, std::string>) {
            return {{"type", "string"}};
        } else if constexpr (std::is_same_v<T, Vec5Array>) {
            return {{"type", "array"}, {"items", number(r)}, {"minItems", 5}, {"maxItems", 5}};
        } else if constexpr (std::is_same_v<T, Vec3Array>) {
            return {{"type", "array"}, {"items", number(r)}, {"minItems", 3}, {"maxItems", 3}};
        } else {
            return nullable(schema_of<typename T::value_type>(r));
        }
    }

  private:
    json& p_;
};

template <class S>
json object_schema(const S& s, json extra) {
    json properties = json::object();
    SchemaProperties p(properties);
    visit_fields(s, p);
    for (auto it = extra.begin(); it != extra.end(); ++it) properties[it.key()] = it.value();
    return {{"type", "object"}, {"properties", properties}, {"additionalProperties", false}};
}

json array_of(json items) {
    return {{"type", "array"}, {"items", std::move(items)}};
}

}  // namespace

std::string mission_field_table() {
    const Mission m;
    std::string out = "| key | default | unit | allowed | meaning |\n|---|---|---|---|---|\n";
    out += "| `name`, `description` | `\"mission\"`, `\"\"` | | text | shown in reports |\n";
    out += "| `seed` | 1 | | integer in [0, 2^64) | parameter variation and noise |\n";
    rows(out, "vehicles", m.vehicles);
    rows(out, "vehicles.parameters", VehicleParameters{});
    rows(out, "vehicles.followers[]", FollowerSpec{});
    rows(out, "vehicles.fleet.formation", FormationSpec{});
    rows(out, "vehicles.fleet.scatter", ScatterSpec{});
    rows(out, "topology.generator", LinkGeneratorSpec{});
    rows(out, "channel", m.channel);
    rows(out, "channel.delay", m.channel.delay);
    rows(out, "channel.acoustic", m.channel.acoustic);
    rows(out, "channel.links[]", LinkSpec{});
    rows(out, "disturbance", m.disturbance);
    rows(out, "disturbance.dofs.{u,v,w,q,r}[]", DisturbanceSegment{});
    rows(out, "environment.current", m.environment.current);
    rows(out, "environment.current.profile[]", CurrentLayer{});
    visit_plain_sections(m, [&](const char* key, const auto& s) {
        rows(out, key, s);
        if constexpr (std::is_same_v<std::decay_t<decltype(s)>, LeaderSpec>) {
            rows(out, "leader.path", s.path);
            out += "| `leader.path.waypoints` | [] | m, m/s | at most " +
                   std::to_string(kMaxPathPoints) +
                   " | waypoints: [x, y, z] or [x, y, z, speed] (of the leg that starts there) |\n";
            out +=
                "| `leader.path.origin` | [0, 0] | m | | lawnmower: the first lane's start x, y "
                "|\n";
            out += "| `leader.path.samples` | [] | s, m | at most " +
                   std::to_string(kMaxPathPoints) +
                   ", t increasing | samples: [t, x, y, z] rows (from `file` when absent) |\n";
        }
    });
    return out;
}

void write_field_table(const std::string& markdown_path) {
    std::string doc = read_regular_file(markdown_path, kMaxMissionFileBytes, "document");
    const std::string begin = kFieldTableBegin;
    const auto a = doc.find(begin), b = doc.find(kFieldTableEnd);
    if (a == std::string::npos || b == std::string::npos || b < a) {
        throw std::runtime_error(markdown_path + " lacks the markers " + begin + " and " +
                                 kFieldTableEnd);
    }
    doc.replace(a + begin.size(), b - a - begin.size(), mission_field_table());
    write_file_durably(markdown_path, doc);
}

json mission_schema() {
    const Mission m;
    const json vec5 = SchemaProperties::schema_of<Vec5Array>(within(-1e6, 1e6));
    const json nullable_vec5 = nullable(vec5);
    json follower = object_schema(FollowerSpec{});
    json override_entry = object_schema(FollowerSpec{}, {{"follower", {{"type", "integer"}}}});
    override_entry["required"] = {"follower"};
    const json fleet = {
        {"type", "object"},
        {"properties",
         {{"count", {{"type", "integer"}, {"minimum", 1}, {"maximum", kMaxFollowers}}},
          {"name_prefix", {{"type", "string"}}},
          {"formation", object_schema(FormationSpec{})},
          {"start",
           {{"type", "object"},
            {"properties", {{"eta", nullable_vec5}, {"nu", nullable_vec5}}},
            {"additionalProperties", false}}},
          {"scatter", object_schema(ScatterSpec{})},
          {"overrides", array_of(override_entry)}}},
        {"required", {"count"}},
        {"additionalProperties", false}};
    const json parameters = nullable(object_schema(VehicleParameters{}));
    const json vehicles = object_schema(m.vehicles, {{"parameters", parameters},
                                                     {"followers", array_of(follower)},
                                                     {"fleet", nullable(fleet)}});
    const json weights = array_of({{"type", "number"}, {"minimum", 0}});
    const json edge = {{"type", "array"},
                       {"items", {{"type", "number"}}},
                       {"minItems", 2},
                       {"maxItems", 3},
                       {"description", "[to, from, weight?], followers 1..n, from 0 the leader"}};
    const json leader_links = {
        {"type", "object"},
        {"properties",
         {{"every", {{"type", "integer"}, {"minimum", 1}}},
          {"nearest", {{"type", "integer"}, {"minimum", 1}}},
          {"weight", {{"type", "number"}, {"minimum", 0}, {"exclusiveMinimum", true}}}}},
        {"additionalProperties", false}};
    const json topology = {{"type", "object"},
                           {"properties",
                            {{"adjacency", array_of(weights)},
                             {"leader", weights},
                             {"generator", nullable(object_schema(LinkGeneratorSpec{}))},
                             {"leader_links", nullable(leader_links)},
                             {"edges", array_of(edge)}}},
                           {"additionalProperties", false}};
    const json delay = object_schema(m.channel.delay);
    const json channel =
        object_schema(m.channel, {{"delay", delay},
                                  {"links", array_of(object_schema(LinkSpec{}))},
                                  {"acoustic", object_schema(m.channel.acoustic)}});
    const json segment = object_schema(DisturbanceSegment{});
    json dofs = {{"type", "object"}, {"additionalProperties", false}};
    for (const auto dof : kDofNames) dofs["properties"][std::string(dof)] = array_of(segment);
    const json disturbance = object_schema(m.disturbance, {{"dofs", dofs}});
    const json vec3 = SchemaProperties::schema_of<Vec3Array>(within(-1e6, 1e6));
    const json grid = {
        {"type", "object"},
        {"description", "the gridded field, as read from `file` (t slowest, z fastest)"},
        {"properties",
         {{"t", array_of({{"type", "number"}})},
          {"x", array_of({{"type", "number"}})},
          {"y", array_of({{"type", "number"}})},
          {"z", array_of({{"type", "number"}})},
          {"velocity", array_of(vec3)}}},
        {"additionalProperties", false}};
    const json current = object_schema(
        m.environment.current,
        {{"profile", array_of(object_schema(CurrentLayer{}))}, {"grid", nullable(grid)}});
    const json environment = {{"type", "object"},
                              {"properties", {{"current", current}}},
                              {"additionalProperties", false}};

    json properties = {
        {"name", {{"type", "string"}}},
        {"description", {{"type", "string"}}},
        {"seed", {{"type", "integer"}, {"minimum", 0}}},
        {"scheme", {{"type", "string"}, {"enum", {"practical", "literal"}}}},
        {"vehicles", vehicles},
        {"topology", topology},
        {"channel", channel},
        {"disturbance", disturbance},
        {"environment", environment},
        {"timeline", array_of({{"type", "object"},
                               {"description", "an action (docs/missions.md, \"Timeline\")"},
                               {"required", {"at", "action"}}})}};
    visit_plain_sections(
        m, [&](const char* key, const auto& s) { properties[key] = object_schema(s); });
    const auto numbers = [](int least, int most) {
        return json{{"type", "array"},
                    {"items", {{"type", "number"}}},
                    {"minItems", least},
                    {"maxItems", most}};
    };
    const json path = object_schema(m.leader.path, {{"waypoints", array_of(numbers(3, 4))},
                                                    {"origin", numbers(2, 2)},
                                                    {"samples", array_of(numbers(4, 4))}});
    properties["leader"] = object_schema(m.leader, {{"path", path}});
    return {{"type", "object"},
            {"description", "A mission (docs/missions.md); absent keys take the defaults."},
            {"properties", properties},
            {"additionalProperties", false}};
}

}  // namespace shoal
