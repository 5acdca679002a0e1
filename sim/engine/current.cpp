#include "sim/engine/current.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>

#include "sim/engine/expression.hpp"

namespace shoal {

namespace {

Vec3 vec(const Vec3Array& a) {
    return Vec3(a[0], a[1], a[2]);
}

// muparser binds its variables by address, so each thread compiles its own parsers of a field
// (once, on first use) and keeps the last few fields' parsers.
struct Parsers {
    std::uint64_t id;
    PlaceExpression north, east, down;
};
constexpr std::size_t kKeptFields = 8;

const Parsers& parsers_of(std::uint64_t id, const CurrentSpec& spec) {
    thread_local std::vector<std::unique_ptr<Parsers>> kept;
    for (const auto& p : kept)
        if (p->id == id) return *p;
    if (kept.size() == kKeptFields) kept.erase(kept.begin());
    kept.push_back(std::make_unique<Parsers>(Parsers{
        id, PlaceExpression(spec.north), PlaceExpression(spec.east), PlaceExpression(spec.down)}));
    return *kept.back();
}

std::atomic<std::uint64_t> next_id{1};

// b + f a as the compiler contracts it where the CPU has FMA (-march=native: one rounding) and
// in two roundings where it has not (the portable build). Written out, so that the plant's lane
// loop, which hoists f a out of its lanes, gives the bits of one place at a time.
double plus_product(double b, double f, double a) {
#ifdef __FMA__
    return std::fma(f, a, b);
#else
    return b + f * a;
#endif
}

// A profile's mix w b + (1 - w) a in the roundings the compiler gave it as an Eigen expression:
// one for (1 - w) a, one for the fused rest where the CPU has FMA.
double mix_of(double w, double a, double b) {
    return plus_product((1.0 - w) * a, w, b);
}

// The cell of `axis` that x falls in, and x's place in it (0..1), held at the ends.
void locate(const std::vector<double>& axis, double x, std::size_t& i, double& w) {
    if (axis.size() < 2 || !(x > axis.front())) {
        i = 0;
        w = 0.0;
        return;
    }
    if (x >= axis.back()) {
        i = axis.size() - 2;
        w = 1.0;
        return;
    }
    i = std::size_t(std::upper_bound(axis.begin(), axis.end(), x) - axis.begin()) - 1;
    w = (x - axis[i]) / (axis[i + 1] - axis[i]);
}

}  // namespace

CurrentField::CurrentField(const CurrentSpec& spec)
    : active_(spec.kind != CurrentKind::none || spec.tidal_amplitude > 0.0), spec_(spec) {
    tidal_axis_ = Vec3(std::cos(spec.tidal_direction), std::sin(spec.tidal_direction), 0.0);
    for (const CurrentLayer& layer : spec.profile)
        layers_.push_back({layer.depth, vec(layer.velocity)});
    if (spec.kind == CurrentKind::expression) {
        id_ = next_id.fetch_add(1);
        parsers_of(id_, spec_);  // compiles here, so that an error surfaces where it is given
    }
}

Vec3 CurrentField::operator()(double t, const Vec3& p) const {
    Vec3 v = base(t, p);
    if (!tidal()) return v;
    const double tide = tide_factor(t);
    for (int k = 0; k < 3; ++k) v[k] = plus_product(v[k], tide, tidal_axis_[k]);
    return v;
}

void CurrentField::operator()(const Instant& now, int count, const double* const place[3],
                              double* const v[3]) const {
    switch (spec_.kind) {
        case CurrentKind::uniform:
            for (int k = 0; k < 3; ++k) std::fill(v[k], v[k] + count, spec_.velocity[k]);
            break;
        case CurrentKind::profile:
            if (layers_.size() == 2) {
                // One interval (the usual profile): layered's arithmetic lane by lane, in loops
                // the compiler vectorises (the division of all lanes at once, the held values
                // chosen by blends), not a call per lane.
                const Layer &lo = layers_[0], &hi = layers_[1];
                for (int k = 0; k < 3; ++k) {
                    const double a = lo.velocity[k], b = hi.velocity[k];
                    for (int l = 0; l < count; ++l) {
                        const double z = place[2][l];
                        const double mix = mix_of((z - lo.depth) / (hi.depth - lo.depth), a, b);
                        v[k][l] = !(z > lo.depth) ? a : z >= hi.depth ? b : mix;
                    }
                }
                break;
            }
            for (int l = 0; l < count; ++l) {
                const Vec3 b = layered(place[2][l]);
                for (int k = 0; k < 3; ++k) v[k][l] = b[k];
            }
            break;
        default:
            for (int l = 0; l < count; ++l) {
                const Vec3 b = base(now.t, Vec3(place[0][l], place[1][l], place[2][l]));
                for (int k = 0; k < 3; ++k) v[k][l] = b[k];
            }
    }
    if (!tidal()) return;
    for (int k = 0; k < 3; ++k) {
        for (int l = 0; l < count; ++l) v[k][l] = plus_product(v[k][l], now.tide, tidal_axis_[k]);
    }
}

double CurrentField::tide_factor(double t) const {
    return spec_.tidal_amplitude *
           std::sin(2.0 * M_PI * t / spec_.tidal_period + spec_.tidal_phase);
}

Vec3 CurrentField::base(double t, const Vec3& p) const {
    switch (spec_.kind) {
        case CurrentKind::none:
            return Vec3::Zero();
        case CurrentKind::uniform:
            return vec(spec_.velocity);
        case CurrentKind::profile:
            return layered(p.z());
        case CurrentKind::gradient: {
            const Vec3 d = p - vec(spec_.origin);
            return vec(spec_.velocity) + d.x() * vec(spec_.dv_dx) + d.y() * vec(spec_.dv_dy) +
                   d.z() * vec(spec_.dv_dz);
        }
        case CurrentKind::expression:
            return expressed(t, p);
        case CurrentKind::grid:
            return gridded(t, p);
    }
    return Vec3::Zero();
}

// Linear in depth between the layers, held beyond the first and the last. No branch on the
// depth: the plant's lanes side by side are above, within and below the layers at once, and the
// branches' mispredictions cost more than the mix computed for every place. The layer above z by
// counting (the first one at or below it, less one), the mix (mix_of), then the held value taken
// instead where z is beyond the layers.
Vec3 CurrentField::layered(double z) const {
    if (layers_.size() < 2) return layers_.empty() ? Vec3::Zero() : layers_.front().velocity;
    std::size_t i = 0;
    for (std::size_t j = 1; j + 1 < layers_.size(); ++j) i += layers_[j].depth < z;
    const Layer &lo = layers_[i], &hi = layers_[i + 1];
    const double w = (z - lo.depth) / (hi.depth - lo.depth);
    Vec3 mix;
    for (int k = 0; k < 3; ++k) mix[k] = mix_of(w, lo.velocity[k], hi.velocity[k]);
    // Chosen by an index, not by a conditional the compiler turns back into branches.
    const bool above = !(z > layers_.front().depth), below = z >= layers_.back().depth;
    const Vec3* const choice[3] = {&mix, &layers_.front().velocity, &layers_.back().velocity};
    return *choice[int(above) + 2 * int(below && !above)];
}

Vec3 CurrentField::expressed(double t, const Vec3& p) const {
    const Parsers& e = parsers_of(id_, spec_);
    return Vec3(e.north(t, p.x(), p.y(), p.z()), e.east(t, p.x(), p.y(), p.z()),
                e.down(t, p.x(), p.y(), p.z()));
}

// Multilinear in t, x, y and z between the grid's points, held beyond its edges.
Vec3 CurrentField::gridded(double t, const Vec3& p) const {
    const CurrentGrid& g = spec_.grid;
    if (g.velocity.empty()) return Vec3::Zero();
    const std::vector<double>* axes[4] = {&g.t, &g.x, &g.y, &g.z};
    const double at[4] = {t, p.x(), p.y(), p.z()};
    std::size_t index[4], size[4];
    double weight[4];
    for (int a = 0; a < 4; ++a) {
        locate(*axes[a], at[a], index[a], weight[a]);
        size[a] = axes[a]->size();
    }
    Vec3 v = Vec3::Zero();
    for (int corner = 0; corner < 16; ++corner) {
        double w = 1.0;
        std::size_t flat = 0;
        for (int a = 0; a < 4; ++a) {
            const bool upper = (corner >> (3 - a)) & 1;
            if (upper && size[a] < 2) {
                w = 0.0;
                break;
            }
            w *= upper ? weight[a] : 1.0 - weight[a];
            flat = flat * size[a] + index[a] + (upper ? 1 : 0);
        }
        if (w != 0.0) v += w * vec(g.velocity[flat]);
    }
    return v;
}

}  // namespace shoal
