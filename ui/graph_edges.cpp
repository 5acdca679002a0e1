#include "ui/graph_edges.hpp"

#include <algorithm>

namespace shoal {

std::vector<GraphEdge> graph_edges(const Mission& m) {
    std::vector<GraphEdge> edges;
    const TopologySpec& t = m.topology;
    const int n = static_cast<int>(t.leader.size());
    for (int i = 0; i < n; ++i) {
        if (t.leader[i] > 0) edges.push_back({i, -1, t.leader[i]});
        if (i >= static_cast<int>(t.adjacency.size())) continue;
        const auto& row = t.adjacency[i];
        for (int j = 0; j < static_cast<int>(row.size()); ++j) {
            if (row[j] > 0) edges.push_back({i, j, row[j]});
        }
    }
    return edges;
}

Mission with_link(const Mission& m, int to, int from, double weight) {
    Mission edited = m;
    TopologySpec& t = edited.topology;
    if (from < 0) {
        t.leader.at(static_cast<std::size_t>(to)) = weight;
    } else {
        t.adjacency.at(static_cast<std::size_t>(to)).at(static_cast<std::size_t>(from)) = weight;
    }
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
