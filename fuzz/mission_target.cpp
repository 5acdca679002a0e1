// Mission loading as `shoal run` and PUT /mission do it: JSON -> validated Mission -> Model ->
// up to 20 steps. A refusal (MissionError) is the right answer to a bad mission; anything else that
// escapes, a model that cannot be built from a validated mission, a running world that is not
// finite, or a mission whose saved form does not load back to itself, is a finding.
#include <algorithm>

#include "fuzz/support.hpp"
#include "fuzz/targets.hpp"
#include "sim/mission/mission_json.hpp"

namespace shoal::fuzz {

namespace {
// 20 steps up to 100 followers, then fewer, at least 2 (the first step and one from a stepped
// world): the same per-follower code runs at any N, and 20 steps of a 10 000-follower fleet took
// seconds under ASan, which starved the fuzzer of inputs.
int steps_for(int followers) {
    return std::clamp(2000 / std::max(followers, 1), 2, 20);
}
}  // namespace

std::string mission_input(std::string_view data) {
    return guarded([&]() -> std::string {
        const nlohmann::json doc = parse_json(data);
        if (doc.is_discarded()) return "";
        Mission m;
        try {
            m = mission_from_json(doc);
        } catch (const MissionError&) {
            return "";
        }
        // Saving then loading gives the same mission (mission_json.hpp), through the text.
        const nlohmann::json saved = mission_to_json(m);
        try {
            const Mission again = mission_from_json(nlohmann::json::parse(saved.dump()));
            if (mission_to_json(again) != saved) return "the saved mission loads back different";
        } catch (const MissionError& e) {
            return std::string("the saved form of an accepted mission is refused: ") + e.what();
        }
        theorem_warnings(m);
        const auto model = make_model(m);
        WorldState world = make_world(*model);
        for (int k = 0; k < steps_for(model->n) && world.status == RunStatus::running; ++k) {
            step(*model, world);
            if (std::string bad = check_world(world); !bad.empty()) return bad;
        }
        return "";
    });
}

}  // namespace shoal::fuzz
