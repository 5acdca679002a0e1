// The mission refusal checks the loader's tests share: a refusal names its JSON path exactly and
// says why in words the test expects (docs/missions.md quotes the same wording).
#pragma once

#include <gtest/gtest.h>

#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "sim/mission/mission.hpp"
#include "sim/mission/mission_json.hpp"

namespace shoal {

// Runs `load` and checks that it refuses at `path` with `keyword` in the reason.
inline void expect_refused(const std::function<void()>& load, const std::string& path,
                           const std::string& keyword) {
    try {
        load();
        ADD_FAILURE() << "accepted; expected a refusal at " << path;
    } catch (const MissionError& e) {
        EXPECT_EQ(e.path(), path) << e.what();
        EXPECT_NE(e.reason().find(keyword), std::string::npos)
            << "reason \"" << e.reason() << "\" lacks \"" << keyword << "\"";
    }
}

inline void expect_json_refused(const nlohmann::json& j, const std::string& path,
                                const std::string& keyword) {
    expect_refused([&] { mission_from_json(j); }, path, keyword);
}

inline void expect_mission_refused(const Mission& m, const std::string& path,
                                   const std::string& keyword) {
    expect_refused([&] { validate_mission(m); }, path, keyword);
}

}  // namespace shoal
