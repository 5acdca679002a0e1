// Live edits through the mission's JSON document: the edited document is read back by the
// mission loader, so an edit is validated (and its errors named by JSON path) exactly as a
// mission file is. One path for every edit: the API's per-resource routes, its merge patches,
// the console's panels and the sweeps' points.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "sim/mission/edit_rules.hpp"
#include "sim/mission/mission.hpp"

namespace shoal {

// `edit` changes the document of `base`; throws MissionError (with the JSON path) when the
// result is not a valid mission, and whatever `edit` throws.
Mission edit_mission_json(const Mission& base, const std::function<void(nlohmann::json&)>& edit);

// The top-level sections of `after`'s document that differ from `before`'s (the timeline left
// out), each whole: what an `edit` action replaces to repeat the change.
nlohmann::json changed_sections(const Mission& before, const Mission& after);

// An edit may change the planned actions of the timeline, not the `applied` first ones: the
// path and the reason when it does.
std::optional<LiveEditRefusal> applied_actions_changed(std::size_t applied, const Mission& running,
                                                       const Mission& edited);

// A JSON Merge Patch (RFC 7396) of the mission document: objects merge, null removes a key (it
// takes its default), arrays are replaced whole.
Mission apply_merge_patch(const Mission& base, const nlohmann::json& patch);

}  // namespace shoal
