#include "sim/engine/path_spline.hpp"

#include <cmath>
#include <stdexcept>

namespace shoal {

namespace {

// The uniform quintic B-spline's basis on one piece, u in [0, 1): row = power of u, column =
// the six control points that act on the piece (times 1/120).
constexpr double kBasis[6][6] = {
    {1, 26, 66, 26, 1, 0},    {-5, -50, 0, 50, 5, 0},  {10, 20, -60, 20, 10, 0},
    {-10, 20, 0, -20, 10, 0}, {5, -20, 30, -20, 5, 0}, {-1, 5, -10, 10, -5, 1},
};

}  // namespace

PathSpline::PathSpline(double step, const std::vector<Vec5>& samples)
    : step_(step), inv_step_(1.0 / step) {
    if (samples.size() < 6 || !(step > 0)) {
        throw std::invalid_argument("a path spline needs a positive step and 6 samples");
    }
    pieces_ = static_cast<long>(samples.size()) - 5;
    poly_.resize(static_cast<std::size_t>(pieces_) * 5);
    for (long j = 0; j < pieces_; ++j) {
        for (int d = 0; d < 5; ++d) {
            std::array<double, kCoefficients>& c = poly_[static_cast<std::size_t>(j * 5 + d)];
            for (int p = 0; p < kCoefficients; ++p) {
                double sum = 0;
                for (int k = 0; k < 6; ++k) sum += kBasis[p][k] * samples[std::size_t(j + k)](d);
                c[std::size_t(p)] = sum / 120.0;
            }
        }
    }
}

namespace {

// The piece holding x = t / step (clamped to the spline's pieces) and x's fraction u within it.
std::size_t piece_at(double x, long pieces, double& u) {
    double piece = std::floor(x);
    if (piece < 0) piece = 0;
    if (piece > double(pieces - 1)) piece = double(pieces - 1);
    u = x - piece;
    return static_cast<std::size_t>(piece);
}

}  // namespace

SplineValue PathSpline::at(double t) const {
    double u = 0.0;
    const std::size_t piece = piece_at(t * inv_step_, pieces_, u);
    const auto* c = &poly_[piece * 5];
    SplineValue s;
    for (int d = 0; d < 5; ++d) {
        const auto& k = c[d];
        s.p(d) = k[0] + u * (k[1] + u * (k[2] + u * (k[3] + u * (k[4] + u * k[5]))));
        s.v(d) =
            (k[1] + u * (2 * k[2] + u * (3 * k[3] + u * (4 * k[4] + u * 5 * k[5])))) * inv_step_;
        s.a(d) =
            (2 * k[2] + u * (6 * k[3] + u * (12 * k[4] + u * 20 * k[5]))) * inv_step_ * inv_step_;
    }
    return s;
}

Vec5 PathSpline::third(double t) const {
    double u = 0.0;
    const std::size_t piece = piece_at(t * inv_step_, pieces_, u);
    const auto* c = &poly_[piece * 5];
    Vec5 j;
    for (int d = 0; d < 5; ++d) {
        const auto& k = c[d];
        j(d) = (6 * k[3] + u * (24 * k[4] + u * 60 * k[5])) * inv_step_ * inv_step_ * inv_step_;
    }
    return j;
}

}  // namespace shoal
