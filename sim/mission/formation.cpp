#include "sim/mission/formation.hpp"

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

#include "sim/engine/leader.hpp"
#include "sim/engine/vehicle.hpp"

namespace shoal {

namespace {

// Uniform in [-1, 1) from the top 53 bits: unlike std::uniform_real_distribution, the same
// numbers from every standard library.
double symmetric_uniform(std::mt19937_64& rng) {
    return static_cast<double>(rng() >> 11) * 0x1.0p-52 - 1.0;
}

}  // namespace

int grid_columns(int columns, int count) {
    if (columns > 0) return columns;
    int c = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(count))));
    while (c > 1 && (c - 1) * (c - 1) >= count) --c;  // guard against rounding up twice
    return std::max(c, 1);
}

std::vector<Vec5Array> formation_slots(const FormationSpec& f, int count) {
    std::vector<Vec5Array> slots(static_cast<std::size_t>(std::max(count, 0)), Vec5Array{});
    const double s = f.spacing;
    const int columns = grid_columns(f.columns, count);
    // Chord between neighbours on the circle = spacing.
    const double circle_radius = count >= 2 ? s / (2.0 * std::sin(std::numbers::pi / count)) : s;
    const double co = std::cos(f.orientation), so = std::sin(f.orientation);
    for (int k = 0; k < count; ++k) {
        double x = 0, y = 0;  // along the pattern's axis (the leader ahead), and across it
        switch (f.pattern) {
            case FormationPattern::grid: {
                const int row = k / columns, column = k % columns;
                x = -(row + 1) * s;
                y = (column - 0.5 * (columns - 1)) * s;
                break;
            }
            case FormationPattern::wedge: {
                const int rank = k / 2 + 1;
                const double side = k % 2 == 0 ? 1.0 : -1.0;
                x = -rank * s * std::cos(f.half_angle);
                y = side * rank * s * std::sin(f.half_angle);
                break;
            }
            case FormationPattern::circle: {
                const double a = std::numbers::pi + 2.0 * std::numbers::pi * k / count;
                x = circle_radius * std::cos(a);
                y = circle_radius * std::sin(a);
                break;
            }
            case FormationPattern::line:  // abreast, one spacing behind the leader
                x = -s;
                y = (k - 0.5 * (count - 1)) * s;
                break;
        }
        slots[static_cast<std::size_t>(k)] = {x * co - y * so, x * so + y * co, 0.0, 0.0, 0.0};
    }
    return slots;
}

std::vector<FollowerSpec> generate_fleet(const FleetSpec& fleet, int count,
                                         const LeaderSpec& leader) {
    Vec5Array start_eta{}, start_nu{};
    if (!fleet.start_eta || !fleet.start_nu) {
        const LeaderState l = leader_state(leader, 0.0);
        const Vec5 nu = earth_to_body(Attitude(l.p), l.v);
        for (int k = 0; k < 5; ++k) {
            start_eta[k] = l.p(k);
            start_nu[k] = nu(k);
        }
    }
    if (fleet.start_eta) start_eta = *fleet.start_eta;
    if (fleet.start_nu) start_nu = *fleet.start_nu;

    const std::vector<Vec5Array> slots = formation_slots(fleet.formation, count);
    std::mt19937_64 rng(fleet.scatter.seed);
    std::vector<FollowerSpec> out(slots.size());
    for (std::size_t i = 0; i < slots.size(); ++i) {
        FollowerSpec& f = out[i];
        f.name = fleet.name_prefix + std::to_string(i + 1);
        f.offset = slots[i];
        f.nu = start_nu;
        double draw[5];
        for (double& d : draw) d = symmetric_uniform(rng);
        for (int k = 0; k < 3; ++k) {
            f.eta[k] = start_eta[k] + slots[i][k] + fleet.scatter.position * draw[k];
        }
        for (int k = 3; k < 5; ++k) {
            f.eta[k] = start_eta[k] + slots[i][k] + fleet.scatter.angle * draw[k];
        }
    }
    return out;
}

}  // namespace shoal
