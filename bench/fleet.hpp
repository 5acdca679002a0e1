// The one fleet of any size built in C++, for the benchmarks and the tests (the engine's, the
// modem's, the console's and the server's at scale; docs/scenario.md section 10): the practical
// mission (missions/paper.json) with n followers AUV1..AUVn on a square grid of slots `spacing`
// apart, a ring both ways in slot order, the leader heard by every `leader_every`-th follower,
// each starting within a metre of its slot.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>

#include "sim/engine/leader.hpp"
#include "sim/mission/mission_json.hpp"

namespace shoal {

inline Mission make_ring_fleet(int n, int leader_every = 10, double spacing = 10.0) {
    Mission m = load_mission_file(std::string(SHOAL_SOURCE_DIR) + "/missions/paper.json");
    m.name = "ring-fleet-" + std::to_string(n);
    const int side = static_cast<int>(std::ceil(std::sqrt(double(n))));
    const LeaderState l0 = leader_state(m.leader, 0.0);
    m.vehicles.followers.assign(std::size_t(n), FollowerSpec{});
    for (int i = 0; i < n; ++i) {
        FollowerSpec& f = m.vehicles.followers[std::size_t(i)];
        f.name = "AUV" + std::to_string(i + 1);
        const double x = spacing * (i % side - 0.5 * (side - 1)), y = spacing * (i / side + 1);
        f.offset = {x, y, 0, 0, 0};
        // A deterministic scatter within a metre of the slot.
        const double a = 2.399963 * i;  // the golden angle
        f.eta = {l0.p(0) + x + 0.7 * std::cos(a), l0.p(1) + y + 0.7 * std::sin(a), 1.0, 0.0,
                 l0.p(4)};
        f.nu = {0.5, 0, 0, 0, 0};
    }
    // Edges sorted by (to, from): the leader (from = -1) first, then the ring neighbours.
    m.topology = TopologySpec{};
    for (int i = 0; i < n; ++i) {
        if (i % leader_every == 0) m.topology.edges.push_back({i, kLeaderSender, 1.0});
        if (n < 2) continue;
        const int prev = (i + n - 1) % n, next = (i + 1) % n;
        const int lo = std::min(prev, next), hi = std::max(prev, next);
        m.topology.edges.push_back({i, lo, 1.0});
        if (hi != lo) m.topology.edges.push_back({i, hi, 1.0});
    }
    return m;
}

}  // namespace shoal
