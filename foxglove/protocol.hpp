// The foxglove.websocket.v1 protocol (github.com/foxglove/ws-protocol, docs/spec.md) as far as
// shoal speaks it: the server's JSON messages (serverInfo, advertise, status, parameterValues),
// its binary frames (message data, time) and the client's requests it answers (subscribe,
// unsubscribe, getParameters, setParameters). Pure functions: the bridge sends what they make.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "foxglove/parameters.hpp"

namespace shoal::foxglove {

inline constexpr std::string_view kSubprotocol = "foxglove.websocket.v1";

struct Channel {
    std::uint32_t id = 0;
    std::string topic, schema_name, schema;  // JSON Schema; messages are JSON
};
// The MCAP recording's channels (record/channels.hpp), numbered from 1.
std::vector<Channel> recording_channels();

enum class StatusLevel { info = 0, warning = 1, error = 2 };

std::string server_info(std::string_view session_id);
std::string advertise(const std::vector<Channel>& channels);
std::string status(StatusLevel level, std::string_view message);
std::string parameter_values(const std::vector<LiveParameter>& parameters,
                             const std::optional<std::string>& id);
// Binary frames: opcode 1, subscription id (u32), log time (u64 ns), the message; opcode 2, the
// server's time (u64 ns). Little-endian, as the protocol has it.
std::string message_data(std::uint32_t subscription, std::uint64_t log_time,
                         std::string_view payload);
std::string time_frame(std::uint64_t ns);

// ---- the client's requests ----
struct Subscribe {
    std::vector<std::pair<std::uint32_t, std::uint32_t>> subscriptions;  // (id, channel id)
};
struct Unsubscribe {
    std::vector<std::uint32_t> subscriptions;
};
struct GetParameters {
    std::vector<std::string> names;
    std::optional<std::string> id;
};
struct SetParameters {
    std::vector<LiveParameter> parameters;
    std::optional<std::string> id;
};
struct OtherRequest {  // a request shoal does not serve (advertise, services, ...)
    std::string op;
};
using ClientRequest =
    std::variant<Subscribe, Unsubscribe, GetParameters, SetParameters, OtherRequest>;

// A request that is not what the protocol says it must be: what is wrong, for a status message.
struct ProtocolError : std::runtime_error {
    using std::runtime_error::runtime_error;
};
ClientRequest parse_request(std::string_view text);

}  // namespace shoal::foxglove
