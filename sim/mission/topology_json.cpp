// The topology's two written forms (docs/missions.md): the article's n x n matrix with the
// leader column, or the sparse form (a generator, leader links by rule, and an edge list).
#include <algorithm>
#include <string>
#include <vector>

#include "sim/mission/json_fields.hpp"
#include "sim/mission/mission_field_visitors.hpp"
#include "sim/mission/mission_sections.hpp"
#include "sim/mission/topology_generators.hpp"

namespace shoal {

namespace {

using nlohmann::json;

// Each entry of the dense form is a_ij >= 0 (a_ii = 0) or a_i0 >= 0; the positive ones become
// edges, visited row by row so that they come out sorted by (to, from), the leader first.
void read_dense_topology(const json& rows, const json& leader, const std::string& path,
                         std::size_t n, TopologySpec& t) {
    const std::string rows_path = child_path(path, "adjacency");
    const std::string leader_path = child_path(path, "leader");
    read_array(rows, rows_path);
    if (rows.size() != n) {
        refuse(rows_path, "expected " + std::to_string(n) + " rows (one per follower), got " +
                              std::to_string(rows.size()));
    }
    read_array(leader, leader_path);
    if (leader.size() != n) {
        refuse(leader_path, "expected " + std::to_string(n) + " entries (one per follower), got " +
                                std::to_string(leader.size()));
    }
    const auto weight = [](const json& v, const std::string& at) {
        const double a = read_number(v, at);
        if (a < 0) refuse(at, "a weight must be finite and non-negative, got " + format_number(a));
        return a;
    };
    t.edges.clear();
    for (std::size_t i = 0; i < n; ++i) {
        const std::string row_path = index_path(rows_path, i);
        const json& row = read_array(rows[i], row_path);
        if (row.size() != n) {
            refuse(row_path, "expected " + std::to_string(n) + " entries (one per follower), got " +
                                 std::to_string(row.size()));
        }
        const int to = static_cast<int>(i);
        if (const double a = weight(leader[i], index_path(leader_path, i)); a > 0) {
            t.edges.push_back({to, kLeaderSender, a});
        }
        for (std::size_t j = 0; j < n; ++j) {
            const std::string at = index_path(row_path, j);
            const double a = weight(row[j], at);
            if (i == j && a != 0) {
                refuse(at, "a follower does not receive from itself: a_ii must be 0, got " +
                               format_number(a));
            }
            if (a > 0) t.edges.push_back({to, static_cast<int>(j), a});
        }
    }
    t.form = TopologyForm::dense;
}

// The sparse form: [to, from] or [to, from, weight], followers 1..n, from 0 the leader, as in
// channel.links and the API's link routes.
// With a recipe the list is applied over what it generates, and weight 0 removes a link.
void read_edge_list(const json& list, const std::string& path, std::size_t n, bool over_recipe,
                    TopologySpec& t) {
    read_array(list, path);
    const int count = static_cast<int>(n);
    t.edges.clear();
    t.edges.reserve(list.size());
    std::vector<std::size_t> written_at;  // JSON index of each edge, for duplicate messages
    for (std::size_t k = 0; k < list.size(); ++k) {
        const std::string at = index_path(path, k);
        const json& e = list[k];
        if (!e.is_array() || e.size() < 2 || e.size() > 3) {
            refuse(at, "expected [to, from] or [to, from, weight], got " +
                           (e.is_array() ? std::to_string(e.size()) + " elements" : describe(e)));
        }
        const int to = read_int(e[0], index_path(at, 0));
        const int from = read_int(e[1], index_path(at, 1));
        if (to < 1 || to > count) {
            refuse(index_path(at, 0), "must be a follower number 1.." + std::to_string(count) +
                                          ", got " + std::to_string(to));
        }
        if (from < 0 || from > count) {
            refuse(index_path(at, 1), "must be 0 (the leader) or a follower number 1.." +
                                          std::to_string(count) + ", got " + std::to_string(from));
        }
        if (from == to) {
            refuse(at, "a follower does not receive from itself: " + std::to_string(to) +
                           " hears " + std::to_string(from));
        }
        double weight = 1.0;
        if (e.size() == 3) {
            weight = read_number(e[2], index_path(at, 2));
            if (over_recipe ? weight < 0 : !(weight > 0)) {
                refuse(index_path(at, 2),
                       over_recipe ? "a link's weight must be positive, or 0 to remove a "
                                     "generated link, got " +
                                         format_number(weight)
                                   : "a link's weight must be positive (leave a link out to "
                                     "remove it), got " +
                                         format_number(weight));
            }
        }
        t.edges.push_back({to - 1, from - 1, weight});
        written_at.push_back(k);
    }
    std::vector<std::size_t> order(t.edges.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        return edge_before(t.edges[a], t.edges[b]);
    });
    std::vector<TopologyEdge> sorted;
    sorted.reserve(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) {
        const TopologyEdge& e = t.edges[order[k]];
        if (k > 0 && !edge_before(t.edges[order[k - 1]], e)) {
            refuse(index_path(path, written_at[order[k]]),
                   "duplicate link: " + index_path(path, written_at[order[k - 1]]) +
                       " already links " + std::to_string(e.to + 1) + " from " +
                       std::to_string(e.from + 1));
        }
        sorted.push_back(e);
    }
    t.edges = std::move(sorted);
}

// {"every": m} or {"nearest": k}, and an optional weight.
void read_leader_links(const json& j, const std::string& path, LeaderLinksSpec& l) {
    const Fields s(j, path, {"every", "nearest", "weight"});
    const json* every = s.find("every");
    const json* nearest = s.find("nearest");
    if ((every == nullptr) == (nearest == nullptr)) {
        refuse(path,
               "give exactly one rule: {\"every\": m} (followers 1, 1 + m, ...) or "
               "{\"nearest\": k} (the k followers nearest the leader's slot)");
    }
    l.rule = every != nullptr ? LeaderRule::every : LeaderRule::nearest;
    l.count = read_int(every != nullptr ? *every : *nearest,
                       s.path(every != nullptr ? "every" : "nearest"));
    s.number("weight", l.weight);
}

// The sparse form: its recipe expanded over the followers' slots, then the list applied.
void read_sparse_topology(const Fields& f, const std::vector<FollowerSpec>& followers,
                          TopologySpec& t) {
    t.generator.reset();
    t.leader_links.reset();
    if (const json* g = f.find("generator"); g != nullptr && !g->is_null()) {
        read_plain(*g, f.path("generator"), t.generator.emplace());
        validate_generator(*t.generator, static_cast<int>(followers.size()));
    }
    if (const json* l = f.find("leader_links"); l != nullptr && !l->is_null()) {
        read_leader_links(*l, f.path("leader_links"), t.leader_links.emplace());
        validate_leader_links(*t.leader_links);
    }
    const bool recipe = t.generator || t.leader_links;
    TopologySpec written;
    if (const json* e = f.find("edges")) {
        read_edge_list(*e, f.path("edges"), followers.size(), recipe, written);
    }
    t.edges = recipe ? apply_written_edges(generated_edges(t, followers), written.edges)
                     : std::move(written.edges);
    t.form = TopologyForm::sparse;
}

}  // namespace

void read_topology(const json& j, const std::string& path,
                   const std::vector<FollowerSpec>& followers, TopologySpec& t) {
    const Fields f(j, path, {"adjacency", "leader", "generator", "leader_links", "edges"});
    const json* rows = f.find("adjacency");
    const json* leader = f.find("leader");
    const bool sparse = f.find("generator") || f.find("leader_links") || f.find("edges");
    if (sparse && (rows != nullptr || leader != nullptr)) {
        refuse(f.path(rows != nullptr ? "adjacency" : "leader"),
               "a topology is either the matrix (adjacency and leader) or the sparse form "
               "(generator, leader_links, edges), not both");
    }
    if (sparse) {
        read_sparse_topology(f, followers, t);
    } else if (rows != nullptr || leader != nullptr) {
        if (rows == nullptr) {
            refuse(f.path("adjacency"), "the matrix form needs adjacency and leader");
        }
        if (leader == nullptr)
            refuse(f.path("leader"), "the matrix form needs adjacency and leader");
        read_dense_topology(*rows, *leader, path, followers.size(), t);
        t.generator.reset();
        t.leader_links.reset();
    }
}

// The form it was written in: the matrix, or [to, from, weight] 1-based (from 0: the leader).
template <class Json>
Json topology_json(const Mission& m) {
    const TopologySpec& t = m.topology;
    const std::size_t n = m.vehicles.followers.size();
    Json j;
    if (t.form == TopologyForm::dense) {
        std::vector<std::vector<double>> rows(n, std::vector<double>(n, 0.0));
        std::vector<double> leader(n, 0.0);
        for (const TopologyEdge& e : t.edges) {
            if (e.to < 0 || e.from < kLeaderSender ||
                std::max(e.to, e.from) >= static_cast<int>(n)) {
                continue;  // not a link of this fleet (validate_mission refuses it)
            }
            const auto to = static_cast<std::size_t>(e.to);
            (e.from == kLeaderSender ? leader[to] : rows[to][static_cast<std::size_t>(e.from)]) =
                e.weight;
        }
        j["adjacency"] = Json::array();
        for (const auto& row : rows) j["adjacency"].push_back(Json(row));
        j["leader"] = Json(leader);
        return j;
    }
    if (t.generator) write_section(j["generator"], *t.generator);
    if (const auto& l = t.leader_links) {
        j["leader_links"][std::string(l->rule == LeaderRule::every ? "every" : "nearest")] =
            l->count;
        j["leader_links"]["weight"] = l->weight;
    }
    // Without a recipe every link; with one, what differs from what it generates.
    const bool recipe = t.generator || t.leader_links;
    const std::vector<TopologyEdge> written =
        recipe ? written_difference(generated_edges(t, m.vehicles.followers), t.edges) : t.edges;
    j["edges"] = Json::array();
    for (const TopologyEdge& e : written) {
        j["edges"].push_back(Json::array({e.to + 1, e.from + 1, e.weight}));
    }
    return j;
}

template json topology_json<json>(const Mission&);
template nlohmann::ordered_json topology_json<nlohmann::ordered_json>(const Mission&);

}  // namespace shoal
