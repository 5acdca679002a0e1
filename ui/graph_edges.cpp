#include "ui/graph_edges.hpp"

#include <algorithm>

#include "sim/mission/topology.hpp"

namespace shoal {

std::vector<GraphEdge> graph_edges(const Mission& m) {
    // The mission's edges are already sorted by (to, from), the leader (-1) first.
    std::vector<GraphEdge> edges;
    edges.reserve(m.topology.edges.size());
    for (const TopologyEdge& e : m.topology.edges) {
        if (e.weight > 0) edges.push_back({e.to, e.from == kLeaderSender ? -1 : e.from, e.weight});
    }
    return edges;
}

Mission with_link(const Mission& m, int to, int from, double weight) {
    Mission edited = m;
    set_link_weight(edited.topology, to, from < 0 ? kLeaderSender : from, weight);
    if (weight <= 0) {
        std::erase_if(edited.channel.links,
                      [&](const LinkSpec& l) { return l.to == to + 1 && l.from == from + 1; });
    }
    return edited;
}

std::vector<int> first_edge_of_each(const std::vector<GraphEdge>& edges, int followers) {
    std::vector<int> first(static_cast<std::size_t>(followers) + 1, 0);
    for (const GraphEdge& e : edges) {
        if (e.to >= 0 && e.to < followers) ++first[static_cast<std::size_t>(e.to) + 1];
    }
    for (int i = 0; i < followers; ++i) first[i + 1] += first[i];
    return first;
}

}  // namespace shoal
