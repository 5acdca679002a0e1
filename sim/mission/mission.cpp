// The article's scenario as a Mission (docs/scenario.md sections 1-8).
#include "sim/mission/mission.hpp"

#include <numbers>

#include "sim/mission/scheme.hpp"
#include "sim/mission/topology.hpp"

namespace shoal {

namespace {

// Section 1: per-DOF list of two segments, (0, 400] and (400, end].
std::vector<DisturbanceSegment> two_phase(const char* first, const char* second) {
    return {{400.0, first}, {std::numeric_limits<double>::infinity(), second}};
}

}  // namespace

Mission make_paper_literal_mission() {
    Mission m;
    apply_literal_scheme(m);
    m.name = "paper-literal";

    constexpr double a = std::numbers::pi / 6.0;
    const Vec5Array nu0{0.5, 0, 0, 0, 0};
    // Table 2 start positions; offsets signed to agree with them (docs/scenario.md section 1).
    m.vehicles.followers = {
        {"AUV1", {60, 50, 1, a, a}, nu0, {0, 25, 0, 0, 0}},
        {"AUV2", {110, 0, 1, a, a}, nu0, {25, 0, 0, 0, 0}},
        {"AUV3", {10, 0, 1, a, a}, nu0, {-25, 0, 0, 0, 0}},
        {"AUV4", {110, 50, 1, a, a}, nu0, {25, 25, 0, 0, 0}},
        {"AUV5", {10, 50, 1, a, a}, nu0, {-25, 25, 0, 0, 0}},
    };

    // Topology A: ring 1-2-4-5-3-1 both ways, the leader talks to 1 and 2; written as the
    // article draws it, a 5 x 5 matrix.
    m.topology.form = TopologyForm::dense;
    constexpr int ring[][2] = {{1, 2}, {2, 4}, {4, 5}, {5, 3}, {3, 1}};
    for (const auto& edge : ring) {
        set_link_weight(m.topology, edge[0] - 1, edge[1] - 1, 1.0);
        set_link_weight(m.topology, edge[1] - 1, edge[0] - 1, 1.0);
    }
    set_link_weight(m.topology, 0, kLeaderSender, 1.0);
    set_link_weight(m.topology, 1, kLeaderSender, 1.0);

    // Article eq. (7) and Section 4: body-frame accelerations on surge, pitch and yaw.
    m.disturbance.dofs[0] =
        two_phase("10 - 2*cos(0.05*t) + sin(0.01*t)", "20 - 2*cos(0.1*t) + sin(0.1*t)");
    m.disturbance.dofs[3] =
        two_phase("1.5 + 0.5*cos(0.05*t) + sin(0.01*t)", "5 + 0.5*cos(0.1*t) + sin(0.1*t)");
    m.disturbance.dofs[4] =
        two_phase("0.5 + 0.1*cos(0.05*t) + sin(0.01*t)", "2 + 0.1*cos(0.1*t) + sin(0.1*t)");
    return m;
}

}  // namespace shoal
