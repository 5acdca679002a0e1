#include "control/sig.hpp"

#include <cmath>

namespace shoal {

namespace {

double sign_of(double x) { return (x > 0.0) - (x < 0.0); }

// Applies the section 9 shaping to already computed powers.
void shape_power(const Eigen::Ref<const Eigen::ArrayXd>& x, const Eigen::ArrayXd& abs_x, double a,
                 Eigen::Ref<Eigen::ArrayXd> out, const PowerShape& shape) {
    if (a > 1.0 && std::isfinite(shape.cap)) {
        const double X = shape.cap;
        const double value = std::pow(X, a), slope = a * std::pow(X, a - 1.0);
        out = (abs_x > X).select(x.sign() * (value + slope * (abs_x - X)), out);
    } else if (a < 1.0 && shape.linear_zone > 0.0) {
        const double eps = shape.linear_zone;
        const double slope = std::pow(eps, a - 1.0);
        out = (abs_x < eps).select(slope * x, out);
    }
}

// Per-thread buffers, so the hot loop does not allocate. The sign is kept in its own array:
// Eigen has no packet sign for double, and one scalar op in an expression would make the
// whole exp/log evaluation scalar.
struct Scratch {
    Eigen::ArrayXd abs_x, log_x, sign_x;
};

Scratch& scratch(Eigen::Index size) {
    thread_local Scratch w;
    if (w.abs_x.size() != size) {
        w.abs_x.resize(size);
        w.log_x.resize(size);
        w.sign_x.resize(size);
    }
    return w;
}

}  // namespace

double sig(double x, double a, const PowerShape& shape) {
    const double abs_x = std::abs(x);
    if (a > 1.0 && abs_x > shape.cap) {
        return sign_of(x) * (std::pow(shape.cap, a) + a * std::pow(shape.cap, a - 1.0) * (abs_x - shape.cap));
    }
    if (a < 1.0 && abs_x < shape.linear_zone) return std::pow(shape.linear_zone, a - 1.0) * x;
    return sign_of(x) * std::pow(abs_x, a);
}

void sig_pair(const Eigen::Ref<const Eigen::ArrayXd>& x, double a, double b, Eigen::Ref<Eigen::ArrayXd> out_a,
              Eigen::Ref<Eigen::ArrayXd> out_b, const PowerShape& shape) {
    Scratch& w = scratch(x.size());
    w.abs_x = x.abs();
    w.log_x = w.abs_x.log();
    w.sign_x = x.sign();
    out_a = (a * w.log_x).exp();
    out_a *= w.sign_x;
    out_b = (b * w.log_x).exp();
    out_b *= w.sign_x;
    shape_power(x, w.abs_x, a, out_a, shape);
    shape_power(x, w.abs_x, b, out_b, shape);
}

void sig_sum(const Eigen::Ref<const Eigen::ArrayXd>& x, double a, double b, Eigen::Ref<Eigen::ArrayXd> out) {
    Scratch& w = scratch(x.size());
    w.log_x = x.abs().log();
    w.sign_x = x.sign();
    out = (a * w.log_x).exp() + (b * w.log_x).exp();
    out *= w.sign_x;
}

}  // namespace shoal
