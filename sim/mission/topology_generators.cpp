#include "sim/mission/topology_generators.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <queue>
#include <random>

#include "sim/mission/formation.hpp"

namespace shoal {

namespace {

struct Point {
    double x, y, z;
};

std::vector<Point> slots_of(const std::vector<FollowerSpec>& followers) {
    std::vector<Point> p;
    p.reserve(followers.size());
    for (const auto& f : followers) p.push_back({f.offset[0], f.offset[1], f.offset[2]});
    return p;
}

double distance2(const Point& a, const Point& b) {
    const double dx = a.x - b.x, dy = a.y - b.y, dz = a.z - b.z;
    return dx * dx + dy * dy + dz * dz;
}

// Follower indices sorted by slot x (ties by index): the sweep order of nearest and geometric.
std::vector<int> by_x(const std::vector<Point>& p) {
    std::vector<int> order(p.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return p[a].x < p[b].x; });
    return order;
}

void both_ways(std::vector<TopologyEdge>& out, int i, int j, double w) {
    out.push_back({i, j, w});
    out.push_back({j, i, w});
}

void ring_or_path(std::vector<TopologyEdge>& out, int n, int k, bool wrap, double w) {
    for (int i = 0; i < n; ++i) {
        for (int d = 1; d <= k / 2; ++d) {
            if (i + d < n) {
                both_ways(out, i, i + d, w);
            } else if (wrap && (i + d) % n != i) {
                both_ways(out, i, (i + d) % n, w);
            }
        }
    }
}

void grid(std::vector<TopologyEdge>& out, int n, int columns, bool diagonals, double w) {
    for (int i = 0; i < n; ++i) {
        const int column = i % columns;
        const bool has_right = column + 1 < columns && i + 1 < n;
        if (has_right) both_ways(out, i, i + 1, w);
        if (i + columns < n) both_ways(out, i, i + columns, w);
        if (!diagonals) continue;
        if (has_right && i + columns + 1 < n) both_ways(out, i, i + columns + 1, w);
        if (column > 0 && i + columns - 1 < n) both_ways(out, i, i + columns - 1, w);
    }
}

// Each follower's k nearest (ties by index), linked both ways. The sweep outward in x stops
// once |dx| alone exceeds the k-th distance found.
void nearest(std::vector<TopologyEdge>& out, const std::vector<Point>& p, int k, double w) {
    const int n = static_cast<int>(p.size());
    const std::vector<int> order = by_x(p);
    std::vector<int> rank(p.size());
    for (int r = 0; r < n; ++r) rank[order[r]] = r;
    using Candidate = std::pair<double, int>;  // (distance^2, index): a max-heap of the best k
    for (int i = 0; i < n; ++i) {
        std::priority_queue<Candidate> best;
        const auto consider = [&](int j) {
            const Candidate c{distance2(p[i], p[j]), j};
            if (static_cast<int>(best.size()) < k) {
                best.push(c);
            } else if (c < best.top()) {
                best.pop();
                best.push(c);
            }
        };
        const auto far = [&](int j) {
            const double dx = p[j].x - p[i].x;
            return static_cast<int>(best.size()) == k && dx * dx > best.top().first;
        };
        for (int r = rank[i] + 1; r < n && !far(order[r]); ++r) consider(order[r]);
        for (int r = rank[i] - 1; r >= 0 && !far(order[r]); --r) consider(order[r]);
        for (; !best.empty(); best.pop()) both_ways(out, i, best.top().second, w);
    }
}

// Pairs within the radius, each kept with the probability (one draw per pair in the order
// (i, j), i < j, from the generator's own seed). Follower by follower, its partners j > i found
// by a scan of the x order around it: memory in the followers, however many pairs the radius
// holds, and every pair is drawn for (a fleet whose kept links pass kMaxLinks is refused by
// validate_mission, so drawing stops there).
void geometric(std::vector<TopologyEdge>& out, const std::vector<Point>& p, double radius,
               double probability, std::uint64_t seed, double w) {
    const int n = static_cast<int>(p.size());
    const std::vector<int> order = by_x(p);
    std::vector<int> position(p.size());
    for (int a = 0; a < n; ++a) position[order[a]] = a;
    const double r2 = radius * radius;
    std::mt19937_64 rng(seed);
    std::vector<int> partners;
    for (int i = 0; i < n && out.size() <= static_cast<std::size_t>(kMaxLinks); ++i) {
        partners.clear();
        // The x difference is taken from the lower to the higher in x order, as a sweep from
        // the lower one would: the same pairs on either side.
        for (int b = position[i] - 1; b >= 0 && p[i].x - p[order[b]].x <= radius; --b) {
            const int j = order[b];
            if (j > i && distance2(p[i], p[j]) <= r2) partners.push_back(j);
        }
        for (int b = position[i] + 1; b < n && p[order[b]].x - p[i].x <= radius; ++b) {
            const int j = order[b];
            if (j > i && distance2(p[i], p[j]) <= r2) partners.push_back(j);
        }
        std::sort(partners.begin(), partners.end());
        for (const int j : partners) {
            const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;
            if (u < probability) both_ways(out, i, j, w);
        }
    }
}

void leader_links(std::vector<TopologyEdge>& out, const LeaderLinksSpec& rule,
                  const std::vector<Point>& p) {
    const int n = static_cast<int>(p.size());
    if (rule.count < 1) return;
    if (rule.rule == LeaderRule::every) {
        for (int i = 0; i < n; i += rule.count) out.push_back({i, kLeaderSender, rule.weight});
        return;
    }
    std::vector<int> order(p.size());
    std::iota(order.begin(), order.end(), 0);
    const Point leader{0, 0, 0};
    const auto closer = [&](int a, int b) {
        const double da = distance2(p[a], leader), db = distance2(p[b], leader);
        return da != db ? da < db : a < b;
    };
    const int count = std::min(rule.count, n);
    std::partial_sort(order.begin(), order.begin() + count, order.end(), closer);
    for (int k = 0; k < count; ++k) out.push_back({order[k], kLeaderSender, rule.weight});
}

void sort_unique(std::vector<TopologyEdge>& edges) {
    std::sort(edges.begin(), edges.end(), edge_before);
    edges.erase(std::unique(edges.begin(), edges.end(),
                            [](const TopologyEdge& a, const TopologyEdge& b) {
                                return a.to == b.to && a.from == b.from;
                            }),
                edges.end());
}

}  // namespace

std::vector<TopologyEdge> generated_edges(const TopologySpec& t,
                                          const std::vector<FollowerSpec>& followers) {
    std::vector<TopologyEdge> out;
    const int n = static_cast<int>(followers.size());
    const std::vector<Point> p = slots_of(followers);
    if (const auto& g = t.generator) {
        const double w = g->weight;
        switch (g->pattern) {
            case LinkPattern::ring:
                ring_or_path(out, n, g->neighbours, true, w);
                break;
            case LinkPattern::path:
                ring_or_path(out, n, g->neighbours, false, w);
                break;
            case LinkPattern::grid:
                grid(out, n, grid_columns(g->columns, n), g->neighbours == 8, w);
                break;
            case LinkPattern::nearest:
                nearest(out, p, std::min(g->neighbours, n - 1), w);
                break;
            case LinkPattern::geometric:
                geometric(out, p, g->radius, g->probability, g->seed, w);
                break;
            case LinkPattern::complete:
                if (n <= kMaxCompleteFollowers) {
                    for (int i = 0; i < n; ++i) {
                        for (int j = i + 1; j < n; ++j) both_ways(out, i, j, w);
                    }
                }
                break;
        }
    }
    if (t.leader_links) leader_links(out, *t.leader_links, p);
    sort_unique(out);
    return out;
}

std::vector<TopologyEdge> apply_written_edges(std::span<const TopologyEdge> base,
                                              std::span<const TopologyEdge> written) {
    std::vector<TopologyEdge> out;
    out.reserve(base.size() + written.size());
    std::size_t a = 0, b = 0;
    while (a < base.size() || b < written.size()) {
        if (b == written.size() || (a < base.size() && edge_before(base[a], written[b]))) {
            out.push_back(base[a++]);
            continue;
        }
        const TopologyEdge& w = written[b++];
        if (a < base.size() && !edge_before(w, base[a])) ++a;  // the same link: replaced
        if (w.weight > 0) out.push_back(w);
    }
    return out;
}

std::vector<TopologyEdge> written_difference(std::span<const TopologyEdge> base,
                                             std::span<const TopologyEdge> target) {
    std::vector<TopologyEdge> out;
    std::size_t a = 0, b = 0;
    while (a < base.size() || b < target.size()) {
        if (b == target.size() || (a < base.size() && edge_before(base[a], target[b]))) {
            out.push_back({base[a].to, base[a].from, 0.0});  // generated, then removed
            ++a;
        } else if (a == base.size() || edge_before(target[b], base[a])) {
            out.push_back(target[b++]);  // added
        } else {
            if (base[a].weight != target[b].weight) out.push_back(target[b]);  // re-weighted
            ++a;
            ++b;
        }
    }
    return out;
}

}  // namespace shoal
