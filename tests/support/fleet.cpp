#include "tests/support/fleet.hpp"

#include <cmath>
#include <string>

#include "sim/mission/mission_json.hpp"
#include "sim/mission/topology.hpp"

namespace shoal {

namespace {

// The topology, in the one place that knows the mission's form of it.
void ring_topology(Mission& m, int n) {
    m.topology = TopologySpec{};
    for (int i = 0; i < n; ++i) {
        if (i % 10 == 0) set_link_weight(m.topology, i, kLeaderSender, 1.0);
        if (n > 1) set_link_weight(m.topology, i, (i + n - 1) % n, 1.0);
        if (n > 2) set_link_weight(m.topology, i, (i + 1) % n, 1.0);
    }
}

}  // namespace

Mission make_test_fleet(int n) {
    Mission m = load_mission_file(SHOAL_SOURCE_DIR "/missions/paper.json");
    m.name = "test-fleet-" + std::to_string(n);
    m.controller.coupling = Coupling::local;
    m.channel.links.clear();
    const FollowerSpec model = m.vehicles.followers.at(0);
    const int side = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
    m.vehicles.followers.clear();
    for (int i = 0; i < n; ++i) {
        FollowerSpec f = model;
        f.name = "AUV" + std::to_string(i + 1);
        const double row = i / side, column = i % side;
        f.offset = {-kFleetSpacing * (row + 1), kFleetSpacing * (column - (side - 1) / 2.0), 0.0,
                    0.0, 0.0};
        // The leader starts at (R, 0, 0) of its spiral; each follower a few metres off its slot.
        f.eta = {m.leader.radius + f.offset[0] + 3.0 * std::sin(1.7 * i),
                 f.offset[1] + 3.0 * std::cos(1.3 * i), 1.0, model.eta[3], model.eta[4]};
        m.vehicles.followers.push_back(f);
    }
    ring_topology(m, n);
    validate_mission(m);
    return m;
}

}  // namespace shoal
