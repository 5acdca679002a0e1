#include "control/reachability.hpp"

namespace shoal {

std::vector<int> leader_hops(int n, std::span<const TopologyEdge> edges) {
    const auto inside = [n](const TopologyEdge& e) {
        return e.to >= 0 && e.to < n && e.from >= kLeaderSender && e.from < n && e.weight > 0.0;
    };
    // Receivers of each sender in compressed rows: slot 0 is the leader, slot j + 1 follower j.
    std::vector<int> start(static_cast<std::size_t>(n) + 2, 0);
    for (const TopologyEdge& e : edges) {
        if (inside(e)) ++start[static_cast<std::size_t>(e.from) + 2];
    }
    for (std::size_t s = 1; s < start.size(); ++s) start[s] += start[s - 1];
    std::vector<int> receivers(static_cast<std::size_t>(start.back()));
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (const TopologyEdge& e : edges) {
        if (inside(e)) receivers[static_cast<std::size_t>(fill[e.from + 1]++)] = e.to;
    }

    std::vector<int> hops(static_cast<std::size_t>(n), -1);
    std::vector<int> queue;
    queue.reserve(static_cast<std::size_t>(n));
    const auto visit = [&](int sender_slot, int depth) {
        for (int k = start[sender_slot]; k < start[sender_slot + 1]; ++k) {
            const int i = receivers[static_cast<std::size_t>(k)];
            if (hops[i] < 0) {
                hops[i] = depth;
                queue.push_back(i);
            }
        }
    };
    visit(0, 1);
    for (std::size_t head = 0; head < queue.size(); ++head) {
        const int j = queue[head];
        visit(j + 1, hops[j] + 1);
    }
    return hops;
}

std::vector<int> unreachable_followers(int n, std::span<const TopologyEdge> edges) {
    const std::vector<int> hops = leader_hops(n, edges);
    std::vector<int> missing;
    for (int i = 0; i < n; ++i) {
        if (hops[i] < 0) missing.push_back(i);
    }
    return missing;
}

}  // namespace shoal
