// Selections of vehicles and fields in query parameters (GET /state, /history, /events):
// `vehicles=1-50,AUV7` (1-based index ranges and names, in the order given) and
// `fields=eta,formation_error`. A bad selection is refused (400 bad_query) naming the parameter
// and the item.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "sim/live/sample_series.hpp"
#include "web/http_message.hpp"

namespace shoal {

// 0-based follower indexes, each once, in the order first given. "all" selects every follower,
// "none" none (for an event stream that should carry the fleet summary only).
std::vector<int> parse_vehicles(std::string_view text, const std::vector<std::string>& names,
                                const char* param = "vehicles");

// ?vehicles= of the request, or nullopt when absent.
std::optional<std::vector<int>> vehicles_query(const ApiRequest& req,
                                               const std::vector<std::string>& names);

// Per-vehicle fields of GET /state: the series with a `state` name, and `events`.
struct StateFields {
    std::vector<const SampleSeries*> series;  // in table order
    bool events = true;                       // the follower's trigger events so far
};
StateFields all_state_fields();
// ?fields= of the request (all fields when absent).
StateFields fields_query(const ApiRequest& req);

}  // namespace shoal
