#include "control/sig.hpp"

#include <algorithm>
#include <cmath>

#include "control/scratch.hpp"

namespace shoal {

namespace {

double sign_of(double x) {
    return (x > 0.0) - (x < 0.0);
}

// Applies the section 9 shaping to already computed powers.
void shape_power(const Eigen::Ref<const Eigen::ArrayXd>& x_sign,
                 const Eigen::Ref<const Eigen::ArrayXd>& abs_x, double a,
                 Eigen::Ref<Eigen::ArrayXd> out, const PowerShape& shape) {
    if (a > 1.0 && std::isfinite(shape.cap)) {
        const double X = shape.cap;
        const double value = std::pow(X, a), slope = a * std::pow(X, a - 1.0);
        out = (abs_x > X).select(x_sign * (value + slope * (abs_x - X)), out);
    } else if (a < 1.0 && shape.linear_zone > 0.0) {
        const double eps = shape.linear_zone;
        const double slope = std::pow(eps, a - 1.0);
        out = (abs_x < eps).select(slope * x_sign * abs_x, out);
    }
}

// The sign is kept in its own array: Eigen has no packet sign for double, and one scalar op
// in an expression would make the whole exp/log evaluation scalar.
// Buffers only grow (to the largest block seen), so that steady stepping allocates nothing; each
// call works on their first n entries, which start aligned as a whole array does.
struct Scratch {
    Eigen::ArrayXd abs_x, log_x, sign_x, pb;
    void reserve(Eigen::Index n) {
        if (abs_x.size() >= n) return;
        for (Eigen::ArrayXd* a : {&abs_x, &log_x, &sign_x, &pb})
            a->resize(std::max(n, Eigen::Index(kScratchDoubles)));
    }
};
using Head = Eigen::VectorBlock<Eigen::ArrayXd>;
[[maybe_unused]] const bool kWarmed =
    register_scratch_warmer([] { scratch_buffers<Scratch>().reserve(kScratchDoubles); });

// b / a when it is a whole number from 2 to 8 (the defaults: 1.2 / 0.6 = 2, (7/3) / (1/3) = 7),
// else 0: then |x|^b = (|x|^a)^k by multiplication, one exp instead of two.
int whole_ratio(double a, double b) {
    const double k = b / a;
    const double r = std::round(k);
    return (r >= 2.0 && r <= 8.0 && std::abs(k - r) < 1e-12) ? static_cast<int>(r) : 0;
}

// pa = |x|^a, pb = |x|^b from w.abs_x (sqrt for a = 1/2, where it is cheaper and exact).
void abs_powers(Scratch& w, Eigen::Index n, double a, double b, Eigen::Ref<Eigen::ArrayXd> pa,
                Eigen::Ref<Eigen::ArrayXd> pb) {
    const bool root = a == 0.5;
    const int k = whole_ratio(a, b);
    const Head abs_x = w.abs_x.head(n);
    Head log_x = w.log_x.head(n);
    if (!root || k == 0) log_x = abs_x.log();
    if (root) {
        pa = abs_x.sqrt();
    } else {
        pa = (a * log_x).exp();
    }
    if (k == 0) {
        pb = (b * log_x).exp();
        return;
    }
    pb = pa;
    for (int m = 1; m < k; ++m) pb *= pa;
}

}  // namespace

double sig(double x, double a, const PowerShape& shape) {
    const double abs_x = std::abs(x);
    if (a > 1.0 && abs_x > shape.cap) {
        return sign_of(x) *
               (std::pow(shape.cap, a) + a * std::pow(shape.cap, a - 1.0) * (abs_x - shape.cap));
    }
    if (a < 1.0 && abs_x < shape.linear_zone) return std::pow(shape.linear_zone, a - 1.0) * x;
    return sign_of(x) * std::pow(abs_x, a);
}

void sig_pair(const Eigen::Ref<const Eigen::ArrayXd>& x, double a, double b,
              Eigen::Ref<Eigen::ArrayXd> out_a, Eigen::Ref<Eigen::ArrayXd> out_b,
              const PowerShape& shape) {
    Scratch& w = scratch_buffers<Scratch>();
    const Eigen::Index n = x.size();
    w.reserve(n);
    Head abs_x = w.abs_x.head(n), sign_x = w.sign_x.head(n);
    abs_x = x.abs();
    sign_x = x.sign();
    abs_powers(w, n, a, b, out_a, out_b);
    out_a *= sign_x;
    out_b *= sign_x;
    shape_power(sign_x, abs_x, a, out_a, shape);
    shape_power(sign_x, abs_x, b, out_b, shape);
}

void sig_sum(const Eigen::Ref<const Eigen::ArrayXd>& x, double a, double b,
             Eigen::Ref<Eigen::ArrayXd> out) {
    Scratch& w = scratch_buffers<Scratch>();
    const Eigen::Index n = x.size();
    w.reserve(n);
    Head abs_x = w.abs_x.head(n), sign_x = w.sign_x.head(n), pb = w.pb.head(n);
    abs_x = x.abs();
    sign_x = x.sign();
    abs_powers(w, n, a, b, out, pb);
    out += pb;
    out *= sign_x;
}

}  // namespace shoal
