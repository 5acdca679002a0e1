// The names of the mission's enumerations in JSON, one table per enumeration: the reader, the
// writer, the documentation and the console's choices all read these.
#pragma once

#include <array>
#include <string>
#include <string_view>

#include "sim/mission/mission.hpp"

namespace shoal {

template <class E>
struct Named {
    E value;
    std::string_view name;        // in JSON and the API
    std::string_view label = {};  // in the console, where it differs from the name
};

template <class E>
constexpr std::string_view shown_name(const Named<E>& n) {
    return n.label.empty() ? n.name : n.label;
}

inline constexpr std::array<Named<DelaySpec::Model>, 3> kDelayModels{{
    {DelaySpec::Model::constant, "constant"},
    {DelaySpec::Model::expression, "expression", "expression of t"},
    {DelaySpec::Model::acoustic, "acoustic"},
}};
inline constexpr std::array<Named<Compensation>, 2> kCompensations{{
    {Compensation::none, "none", "none (as received)"},
    {Compensation::predict, "predict", "predict (leader model)"},
}};
inline constexpr std::array<Named<DisturbanceFrame>, 3> kFrames{{
    {DisturbanceFrame::body_acceleration, "body-acceleration",
     "body acceleration (m/s\u00B2, rad/s\u00B2)"},
    {DisturbanceFrame::body_force, "body-force", "body force (N, N m)"},
    {DisturbanceFrame::earth_acceleration, "earth-acceleration",
     "earth acceleration (added to p'')"},
}};
inline constexpr std::array<Named<CurrentKind>, 6> kCurrentKinds{{
    {CurrentKind::none, "none"},
    {CurrentKind::uniform, "uniform"},
    {CurrentKind::profile, "profile"},
    {CurrentKind::gradient, "gradient"},
    {CurrentKind::expression, "expression"},
    {CurrentKind::grid, "grid"},
}};
inline constexpr std::array<Named<PacketErrorModel>, 3> kPacketErrorModels{{
    {PacketErrorModel::none, "none"},
    {PacketErrorModel::logistic, "logistic"},
    {PacketErrorModel::sonar, "sonar"},
}};
inline constexpr std::array<Named<CollisionRule>, 3> kCollisionRules{{
    {CollisionRule::none, "none"},
    {CollisionRule::both, "both"},
    {CollisionRule::weaker, "weaker"},
}};
inline constexpr std::array<Named<InitialEstimate>, 2> kInitialEstimates{{
    {InitialEstimate::zero, "zero"},
    {InitialEstimate::leader_plan, "leader-plan", "leader plan"},
}};
inline constexpr std::array<Named<Coupling>, 2> kCouplings{{
    {Coupling::paper, "paper", "paper (L+R)^-1"},
    {Coupling::local, "local"},
}};
inline constexpr std::array<Named<Holds>, 2> kHolds{{
    {Holds::control, "control"},
    {Holds::broadcast, "broadcast"},
}};
inline constexpr std::array<Named<TriggerMode>, 2> kTriggerModes{{
    {TriggerMode::event, "event"},
    {TriggerMode::time, "time", "time (every sample)"},
}};
inline constexpr std::array<Named<DisturbanceObserver>, 3> kDisturbanceObservers{{
    {DisturbanceObserver::fxtdo, "fxtdo", "FxTDO"},
    {DisturbanceObserver::linear_do, "do", "linear DO"},
    {DisturbanceObserver::eso, "eso", "ESO"},
}};
inline constexpr std::array<Named<ControlLaw>, 3> kControlLaws{{
    {ControlLaw::et_fxsmc, "et-fxsmc", "ET-FxSMC"},
    {ControlLaw::fsmc, "fsmc", "FSMC"},
    {ControlLaw::fxetc, "fxetc", "FxETC"},
}};
inline constexpr std::array<Named<PathKind>, 5> kPathKinds{{
    {PathKind::spiral, "spiral"},
    {PathKind::waypoints, "waypoints"},
    {PathKind::lawnmower, "lawnmower"},
    {PathKind::expression, "expression"},
    {PathKind::samples, "samples"},
}};
inline constexpr std::array<Named<PathEnd>, 3> kPathEnds{{
    {PathEnd::hold, "hold"},
    {PathEnd::loop, "loop"},
    {PathEnd::reverse, "reverse"},
}};
inline constexpr std::array<std::string_view, 2> kPresets{"formation-literature", "remus100"};

inline constexpr std::array<Named<FormationPattern>, 4> kFormationPatterns{{
    {FormationPattern::grid, "grid"},
    {FormationPattern::wedge, "wedge"},
    {FormationPattern::circle, "circle"},
    {FormationPattern::line, "line"},
}};
inline constexpr std::array<Named<LinkPattern>, 6> kLinkPatterns{{
    {LinkPattern::ring, "ring"},
    {LinkPattern::path, "path"},
    {LinkPattern::grid, "grid"},
    {LinkPattern::nearest, "nearest"},
    {LinkPattern::geometric, "geometric"},
    {LinkPattern::complete, "complete"},
}};
inline constexpr std::array<Named<LeaderRule>, 2> kLeaderRules{{
    {LeaderRule::nearest, "nearest"},
    {LeaderRule::every, "every"},
}};

inline constexpr std::array<Named<ActionKind>, 12> kActionKinds{{
    {ActionKind::link_down, "link_down"},
    {ActionKind::link_up, "link_up"},
    {ActionKind::links_down, "links_down"},
    {ActionKind::links_up, "links_up"},
    {ActionKind::vehicle_lost, "vehicle_lost"},
    {ActionKind::vehicle_rejoin, "vehicle_rejoin"},
    {ActionKind::formation, "formation"},
    {ActionKind::channel, "channel"},
    {ActionKind::gust, "gust"},
    {ActionKind::gains, "gains"},
    {ActionKind::topology, "topology"},
    {ActionKind::edit, "edit"},
}};

// DOF keys of disturbance.dofs, in the order of Mission::disturbance.dofs.
inline constexpr std::array<std::string_view, 5> kDofNames{"u", "v", "w", "q", "r"};

template <class E, std::size_t N>
inline std::string name_of(const std::array<Named<E>, N>& table, E value) {
    for (const auto& entry : table) {
        if (entry.value == value) return std::string(entry.name);
    }
    return "";  // every enumerator is in its table; unreachable for valid values
}

template <class Range>
std::string quoted_list(const Range& names) {
    std::string out;
    for (const auto& name : names) {
        if (!out.empty()) out += ", ";
        out += "\"" + std::string(name) + "\"";
    }
    return out;
}

}  // namespace shoal
