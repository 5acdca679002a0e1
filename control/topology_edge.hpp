// One directed link of the communication graph (article Section 2.3): follower `to` hears `from`
// with weight a_{to,from} > 0. Followers are 0-based; `from == kLeaderSender` is the leader
// (the weight is then a_{to,0}). A topology is a list of these, sorted by (to, from).
#pragma once

namespace shoal {

inline constexpr int kLeaderSender = -1;

struct TopologyEdge {
    int to = 0;
    int from = 0;
    double weight = 1.0;
    friend bool operator==(const TopologyEdge&, const TopologyEdge&) = default;
};

// The order of a topology's edges: by receiver, then by sender (the leader first).
inline bool edge_before(const TopologyEdge& a, const TopologyEdge& b) {
    return a.to != b.to ? a.to < b.to : a.from < b.from;
}

}  // namespace shoal
