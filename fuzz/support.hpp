// What the fuzz targets share: the verdict helpers and the paper mission they start from.
#pragma once

#include <cmath>
#include <exception>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "sim/engine/world.hpp"
#include "sim/mission/mission.hpp"

namespace shoal::fuzz {

// Runs `body`, turning an exception nobody expected into a finding: every refusal the code
// under test makes on purpose is caught inside `body` and answered "".
template <class Body>
std::string guarded(Body&& body) {
    try {
        return body();
    } catch (const std::exception& e) {
        return std::string("unexpected exception: ") + e.what();
    } catch (...) {
        return "unexpected exception of a non-standard type";
    }
}

// The JSON document in `data`, or discarded when it is not JSON (not a finding: the server
// answers 400 before any of our code sees it).
inline nlohmann::json parse_json(std::string_view data) {
    return nlohmann::json::parse(data.begin(), data.end(), nullptr, false);
}

// missions/paper.json, loaded once (SHOAL_SOURCE_DIR is compiled in).
const Mission& paper_mission();

// A running world must stay finite (world.hpp: step leaves `diverged` instead).
std::string check_world(const WorldState& s);

}  // namespace shoal::fuzz
