#include "foxglove/protocol.hpp"

#include <nlohmann/json.hpp>

#include "record/channels.hpp"

namespace shoal::foxglove {

namespace {

using nlohmann::json;

void little_endian(std::string& out, std::uint64_t value, int bytes) {
    for (int k = 0; k < bytes; ++k) out.push_back(static_cast<char>((value >> (8 * k)) & 0xff));
}

const json& member(const json& j, const char* name) {
    const auto it = j.find(name);
    if (it == j.end()) throw ProtocolError(std::string("missing \"") + name + "\"");
    return *it;
}

std::uint32_t id_of(const json& j, const char* what) {
    if (!j.is_number_unsigned() || j.get<std::uint64_t>() > 0xffffffffu)
        throw ProtocolError(std::string(what) + " must be a whole number below 2^32");
    return j.get<std::uint32_t>();
}

std::optional<std::string> request_id(const json& j) {
    const auto it = j.find("id");
    if (it == j.end()) return std::nullopt;
    if (!it->is_string()) throw ProtocolError("\"id\" must be a string");
    return it->get<std::string>();
}

}  // namespace

std::vector<Channel> recording_channels() {
    std::vector<Channel> out;
    for (const auto& spec : recording::channel_specs(false)) {
        out.push_back({static_cast<std::uint32_t>(out.size() + 1), std::string(spec.topic),
                       spec.schema_name, spec.schema});
    }
    return out;
}

std::string server_info(std::string_view session_id) {
    return json{{"op", "serverInfo"},
                {"name", "shoal"},
                {"capabilities", {"time", "parameters"}},
                {"supportedEncodings", {"json"}},
                {"metadata", {{"shoal.format", std::string(recording::kFormatVersion)}}},
                {"sessionId", session_id}}
        .dump();
}

std::string advertise(const std::vector<Channel>& channels) {
    json list = json::array();
    for (const Channel& c : channels) {
        list.push_back({{"id", c.id},
                        {"topic", c.topic},
                        {"encoding", "json"},
                        {"schemaName", c.schema_name},
                        {"schema", c.schema},
                        {"schemaEncoding", "jsonschema"}});
    }
    return json{{"op", "advertise"}, {"channels", list}}.dump();
}

std::string status(StatusLevel level, std::string_view message) {
    return json{{"op", "status"}, {"level", static_cast<int>(level)}, {"message", message}}.dump();
}

std::string parameter_values(const std::vector<LiveParameter>& parameters,
                             const std::optional<std::string>& id) {
    json list = json::array();
    for (const LiveParameter& p : parameters)
        list.push_back({{"name", p.name}, {"value", p.value}, {"type", "float64"}});
    json out{{"op", "parameterValues"}, {"parameters", list}};
    if (id) out["id"] = *id;
    return out.dump();
}

std::string message_data(std::uint32_t subscription, std::uint64_t log_time,
                         std::string_view payload) {
    std::string out;
    out.reserve(13 + payload.size());
    out.push_back(1);
    little_endian(out, subscription, 4);
    little_endian(out, log_time, 8);
    out.append(payload);
    return out;
}

std::string time_frame(std::uint64_t ns) {
    std::string out(1, 2);
    little_endian(out, ns, 8);
    return out;
}

ClientRequest parse_request(std::string_view text) {
    const json j = json::parse(text, nullptr, false);
    if (j.is_discarded() || !j.is_object()) throw ProtocolError("a request must be a JSON object");
    const json& op = member(j, "op");
    if (!op.is_string()) throw ProtocolError("\"op\" must be a string");
    const std::string name = op.get<std::string>();
    if (name == "subscribe") {
        Subscribe s;
        const json& list = member(j, "subscriptions");
        if (!list.is_array()) throw ProtocolError("\"subscriptions\" must be an array");
        for (const json& e : list) {
            if (!e.is_object()) throw ProtocolError("a subscription must be an object");
            s.subscriptions.emplace_back(id_of(member(e, "id"), "a subscription's id"),
                                         id_of(member(e, "channelId"), "a channelId"));
        }
        return s;
    }
    if (name == "unsubscribe") {
        Unsubscribe u;
        const json& list = member(j, "subscriptionIds");
        if (!list.is_array()) throw ProtocolError("\"subscriptionIds\" must be an array");
        for (const json& e : list) u.subscriptions.push_back(id_of(e, "a subscription id"));
        return u;
    }
    if (name == "getParameters") {
        GetParameters g;
        const json& list = member(j, "parameterNames");
        if (!list.is_array()) throw ProtocolError("\"parameterNames\" must be an array");
        for (const json& e : list) {
            if (!e.is_string()) throw ProtocolError("a parameter name must be a string");
            g.names.push_back(e.get<std::string>());
        }
        g.id = request_id(j);
        return g;
    }
    if (name == "setParameters") {
        SetParameters s;
        const json& list = member(j, "parameters");
        if (!list.is_array()) throw ProtocolError("\"parameters\" must be an array");
        for (const json& e : list) {
            if (!e.is_object()) throw ProtocolError("a parameter must be an object");
            const json& n = member(e, "name");
            if (!n.is_string()) throw ProtocolError("a parameter's name must be a string");
            const json& v = member(e, "value");
            if (!v.is_number()) {
                throw ProtocolError(n.get<std::string>() +
                                    ": a live parameter's value is a number (float64)");
            }
            s.parameters.push_back({n.get<std::string>(), v.get<double>()});
        }
        s.id = request_id(j);
        return s;
    }
    return OtherRequest{name};
}

}  // namespace shoal::foxglove
