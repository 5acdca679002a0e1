#include "sim/mission/topology.hpp"

#include <algorithm>

namespace shoal {

namespace {

auto find_link(std::vector<TopologyEdge>& edges, int to, int from) {
    return std::lower_bound(edges.begin(), edges.end(), TopologyEdge{to, from, 0.0}, edge_before);
}

}  // namespace

double link_weight(const TopologySpec& t, int to, int from) {
    const auto it =
        std::lower_bound(t.edges.begin(), t.edges.end(), TopologyEdge{to, from, 0.0}, edge_before);
    return it != t.edges.end() && it->to == to && it->from == from ? it->weight : 0.0;
}

void set_link_weight(TopologySpec& t, int to, int from, double weight) {
    const auto it = find_link(t.edges, to, from);
    const bool present = it != t.edges.end() && it->to == to && it->from == from;
    if (!(weight > 0.0)) {
        if (present) t.edges.erase(it);
    } else if (present) {
        it->weight = weight;
    } else {
        t.edges.insert(it, TopologyEdge{to, from, weight});
    }
}

std::span<const TopologyEdge> links_to(const TopologySpec& t, int to) {
    const auto first = std::lower_bound(t.edges.begin(), t.edges.end(),
                                        TopologyEdge{to, kLeaderSender, 0.0}, edge_before);
    const auto last = std::lower_bound(first, t.edges.end(),
                                       TopologyEdge{to + 1, kLeaderSender, 0.0}, edge_before);
    return {first, last};
}

}  // namespace shoal
