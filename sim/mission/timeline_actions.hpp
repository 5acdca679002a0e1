// What each action of a scenario timeline does to the running mission (docs/missions.md,
// "Timeline"), and the check of a whole timeline against its mission. Pure: the live run
// (sim/live/timeline_player.hpp) decides when; this says what.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "sim/mission/mission.hpp"

namespace shoal {

// A formation change under way: the offsets go from `from` to `to` over [start, end] along the
// quintic smoothstep s = 10 u^3 - 15 u^4 + 6 u^5 (u the fraction of the transition), so the
// slots' velocity and acceleration stay continuous and start and end at zero.
struct FormationBlend {
    std::vector<Vec5Array> from, to;
    double start = 0.0, end = 0.0;
};

// An action as it took effect: its index in the plan, when, and who is cut off from the leader
// after it (0-based, sorted).
struct AppliedAction {
    std::size_t index = 0;
    double t = 0.0;
    ActionKind action = ActionKind::edit;
    std::vector<int> cut_off;
};

// Applies `a` to `m`, the mission as the timeline has made it so far (its effects included).
// Throws MissionError at `path` (e.g. "timeline[3]") with the reason when the action does not
// fit the mission: a link that is not there, a follower out of range, an edit that does not
// validate, or a cut-off follower under the paper coupling. Returns the blend a formation
// change with a transition starts (m keeps its offsets until the blend moves them).
std::optional<FormationBlend> apply_action(Mission& m, const TimelineAction& a,
                                           const std::string& path);

// Writes the blend's offsets at time t into m's followers (the end's from `end` on).
void blend_offsets(Mission& m, const FormationBlend& b, double t);

// Followers with no path from the leader in the graph the model builds (0-based, sorted): the
// lost ones, and those whose links a timeline took down.
std::vector<int> cut_off_followers(const Mission& m);

// Applies every action in turn to a copy of `m`; throws MissionError at timeline[k] for the
// first that does not fit. Returns a warning for each action after which followers are cut off
// from the leader: accepted, since that is the fault under study, but said.
std::vector<std::string> validate_timeline(const Mission& m);

}  // namespace shoal
